#pragma once
//! Process-wide and per-thread ODE set-up, and the RAII owners of ODE's handles. Every simulated
//! world goes through these, so that trials can run side by side in worker threads.

#include <memory>

#include <ode/ode.h>

namespace graspctl::sim {

//! Initialises ODE once per process (dInitODE2 behind a std::call_once), allocates ODE's data for
//! the calling thread once per thread, and routes ODE's messages to a per-thread counter instead
//! of stderr. Call it before any other ODE function on every thread that simulates; it is cheap
//! after the first call. ODE is never closed: its per-process data lives until the process exits.
void ensure_ode_thread();

//! ODE messages (LCP warnings) seen on this thread since it started [-].
int ode_messages_on_this_thread() noexcept;

struct WorldDeleter {
  void operator()(dxWorld* w) const noexcept { dWorldDestroy(w); }
};
struct SpaceDeleter {
  void operator()(dxSpace* s) const noexcept { dSpaceDestroy(s); }
};
struct JointGroupDeleter {
  void operator()(dxJointGroup* g) const noexcept { dJointGroupDestroy(g); }
};
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const noexcept { dThreadingFreeImplementation(t); }
};

//! The one owner of a world (which owns its bodies and joints).
using WorldPtr = std::unique_ptr<dxWorld, WorldDeleter>;
//! The one owner of a collision space (which owns its geoms: dSpaceSetCleanup(1)).
using SpacePtr = std::unique_ptr<dxSpace, SpaceDeleter>;
//! The one owner of a joint group (the contact joints of one step).
using JointGroupPtr = std::unique_ptr<dxJointGroup, JointGroupDeleter>;
//! The one owner of a world's self-threaded stepping implementation.
using ThreadingPtr = std::unique_ptr<dxThreadingImplementation, ThreadingDeleter>;

}  // namespace graspctl::sim
