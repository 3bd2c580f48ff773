#include "sim/ode_support.hpp"

#include <cstdarg>
#include <mutex>

namespace graspctl::sim {
namespace {

thread_local int t_messages = 0;
thread_local bool t_thread_ready = false;

// ODE's messages go to the stepping thread's counter; the trial reports the count
void count_message(int /*errnum*/, const char* /*msg*/, va_list /*ap*/) {
  ++t_messages;
}

}  // namespace

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&count_message);
  });
  if (!t_thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    t_thread_ready = true;
  }
}

int ode_messages_on_this_thread() noexcept {
  return t_messages;
}

}  // namespace graspctl::sim
