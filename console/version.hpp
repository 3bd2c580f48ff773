#pragma once
//! The program's version and the git commit it was built from (generated at build time).

namespace graspctl {
//! Release version, for example "0.1.0".
const char* version() noexcept;
//! Short hash of the commit the binary was built from, "-dirty" appended when the tree had changes.
const char* git_commit() noexcept;
}  // namespace graspctl
