#pragma once
/// The soilcal database schema as numbered migrations (PRAGMA user_version tracks them).

#include <vector>

#include "store/database.hpp"

namespace soilcal::store {

const std::vector<Migration>& schema_migrations();

/// Opens the database and brings its schema up to date.
Database open_store(const std::string& path);

}  // namespace soilcal::store
