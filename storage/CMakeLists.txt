# The SQLite trial database: schema, migrations, writers and readers.
graspctl_library(storage
  SOURCES database.cpp export.cpp output_guard.cpp runner_claims.cpp schema.cpp text_limits.cpp
    trial_store.cpp
  DEPENDS graspctl::controller SQLite::SQLite3
  PRIVATE_DEPENDS fmt::fmt nlohmann_json::nlohmann_json)
