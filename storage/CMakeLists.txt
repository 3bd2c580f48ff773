# The SQLite trial database: schema, migrations, writers and readers.
graspctl_library(storage
  DEPENDS graspctl::controller SQLite::SQLite3)
