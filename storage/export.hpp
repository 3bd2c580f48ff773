#pragma once
//! Query results as CSV, JSON or an aligned table (written with controller/output_file.hpp).

#include <string>

#include "storage/trial_store.hpp"

namespace graspctl {

//! RFC 4180 CSV: a header line of column names, then one line per row; NULL is an empty field.
std::string to_csv(const QueryResult& result);
//! A JSON array with one object per row, keys in column order; NULL is null.
std::string to_json(const QueryResult& result);
//! An aligned plain-text table of the given columns (all if empty), for a terminal: control
//! characters, invalid UTF-8 and the bytes of blobs shown as \xHH.
std::string to_table(const QueryResult& result, const std::vector<std::string>& columns = {});

}  // namespace graspctl
