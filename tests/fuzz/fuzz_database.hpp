#pragma once
// The trial database the query fuzz targets read: a small swept campaign with some results.

#include <filesystem>

#include "storage/database.hpp"

namespace graspctl::fuzz {

//! Creates (or replaces) a graspctl database at path holding the campaign "fuzz": the glue stick,
//! form 2, top, offsets 0 and 10 mm, both strategies, controller.stiffness_scale swept over two
//! values, every other trial finished (half of them successes).
void write_fuzz_database(const std::filesystem::path& path);

}  // namespace graspctl::fuzz
