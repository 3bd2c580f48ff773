#pragma once
//! What tells the data of two installations apart: every rank's trials read the hand model and
//! the object catalogue from its own data folder, so two nodes whose files differ would store
//! different rows for the same plan. Rank 0 compares every rank's fingerprint with its own.

#include <cstdint>
#include <filesystem>

namespace graspctl::cluster {

//! FNV-1a (64 bit) over the bytes of hands/dlr_hit2.toml and objects.toml under dir, in that
//! order, each preceded by its size; a missing file counts as empty.
std::uint64_t data_fingerprint(const std::filesystem::path& dir);

}  // namespace graspctl::cluster
