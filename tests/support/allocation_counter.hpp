#pragma once
//! Counts every allocation of the process through a replaced global operator new, for the tests
//! that prove a real-time cycle allocates nothing. The replacement is global: link the
//! graspctl_allocation_counter library only into a test program of its own.

namespace graspctl::test {

//! Allocations (operator new and new[]) since the program started.
long allocations() noexcept;

}  // namespace graspctl::test
