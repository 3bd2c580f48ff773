#pragma once
//! Query results as CSV or JSON, and writing a file so that it is never seen half-written.

#include <filesystem>
#include <string>
#include <string_view>

#include "storage/trial_store.hpp"

namespace graspctl {

//! RFC 4180 CSV: a header line of column names, then one line per row; NULL is an empty field.
std::string to_csv(const QueryResult& result);
//! A JSON array with one object per row, keys in column order; NULL is null.
std::string to_json(const QueryResult& result);
//! An aligned plain-text table of the given columns (all if empty), for a terminal.
std::string to_table(const QueryResult& result, const std::vector<std::string>& columns = {});

//! Writes content to a temporary file beside path, flushes it to disk and renames it over path,
//! so that path holds either its old content or all of the new. Throws StorageError naming the
//! path if the folder does not exist or cannot be written; leaves no temporary file behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace graspctl
