#include "store/schema.hpp"

namespace soilcal::store {

const std::vector<Migration>& schema_migrations() {
  static const std::vector<Migration> m{
      {1, R"sql(
CREATE TABLE campaigns (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL,
  spec_json     TEXT NOT NULL,
  state         TEXT NOT NULL CHECK (state IN ('queued','running','done','failed','cancelled')),
  current_stage TEXT,
  result_json   TEXT,            -- the fitted parameter set with provenance
  error         TEXT,
  created_at    REAL NOT NULL,
  updated_at    REAL NOT NULL
);
CREATE TABLE stages (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  name          TEXT NOT NULL,   -- pb, sa, bb, solve, verify (verify_2, ... for later attempts)
  ordinal       INTEGER NOT NULL,
  state         TEXT NOT NULL CHECK (state IN ('running','done','failed','cancelled')),
  design_json   TEXT,
  analysis_json TEXT,
  started_at    REAL NOT NULL,
  finished_at   REAL,
  UNIQUE (campaign_id, name)
);
CREATE TABLE points (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  stage_id      INTEGER NOT NULL REFERENCES stages(id) ON DELETE CASCADE,
  idx           INTEGER NOT NULL,  -- standard order within the stage's design
  coded_json    TEXT NOT NULL,
  params_json   TEXT NOT NULL,     -- the complete parameter set the rig runs
  UNIQUE (stage_id, idx)
);
CREATE TABLE runs (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  point_id      INTEGER NOT NULL REFERENCES points(id) ON DELETE CASCADE,
  replicate     INTEGER NOT NULL,
  seed          INTEGER NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('queued','running','done','failed','cancelled')),
  attempts      INTEGER NOT NULL DEFAULT 0,  -- how many times a worker started it
  response      REAL,
  result_json   TEXT,
  error         TEXT,
  progress      REAL NOT NULL DEFAULT 0,
  phase         TEXT,
  wall_s        REAL,
  started_at    REAL,
  finished_at   REAL,
  UNIQUE (point_id, replicate)
);
CREATE INDEX runs_by_status ON runs (status, campaign_id);
CREATE TABLE events (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  at            REAL NOT NULL,
  kind          TEXT NOT NULL,
  message       TEXT NOT NULL
);
CREATE TABLE measurements (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  test          TEXT NOT NULL,   -- angle_of_repose, direct_shear
  data_json     TEXT NOT NULL,
  created_at    REAL NOT NULL
);
CREATE TABLE solutions (
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  rank          INTEGER NOT NULL,
  solution_json TEXT NOT NULL,
  UNIQUE (campaign_id, rank)
);
)sql"},
      // 2: a point may run another test than the campaign's rig (the direct shear validation of an
      // AoR campaign): its rig, preset and test conditions (normal stress), '{}' = the campaign's.
      // The identical-run index serves the result cache: a rig is deterministic in (parameters,
      // test, seed), so a finished twin's result is reused instead of simulated again.
      {2, R"sql(
ALTER TABLE points ADD COLUMN test_json TEXT NOT NULL DEFAULT '{}';
CREATE INDEX points_identity ON points (params_json, test_json);
)sql"},
      // 3: ids are never reused (issue 13): a client holding the id of a deleted campaign or run
      // must get a 404, not another campaign. AUTOINCREMENT needs a rebuild of the two tables;
      // the data are copied and the foreign keys of the other tables still point to them.
      {3, R"sql(
CREATE TABLE campaigns_v3 (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  name          TEXT NOT NULL,
  spec_json     TEXT NOT NULL,
  state         TEXT NOT NULL CHECK (state IN ('queued','running','done','failed','cancelled')),
  current_stage TEXT,
  result_json   TEXT,
  error         TEXT,
  created_at    REAL NOT NULL,
  updated_at    REAL NOT NULL
);
INSERT INTO campaigns_v3 SELECT id, name, spec_json, state, current_stage, result_json, error, created_at, updated_at
  FROM campaigns;
DROP TABLE campaigns;
ALTER TABLE campaigns_v3 RENAME TO campaigns;
CREATE TABLE runs_v3 (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  point_id      INTEGER NOT NULL REFERENCES points(id) ON DELETE CASCADE,
  replicate     INTEGER NOT NULL,
  seed          INTEGER NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('queued','running','done','failed','cancelled')),
  attempts      INTEGER NOT NULL DEFAULT 0,
  response      REAL,
  result_json   TEXT,
  error         TEXT,
  progress      REAL NOT NULL DEFAULT 0,
  phase         TEXT,
  wall_s        REAL,
  started_at    REAL,
  finished_at   REAL,
  UNIQUE (point_id, replicate)
);
INSERT INTO runs_v3 SELECT id, campaign_id, point_id, replicate, seed, status, attempts, response, result_json, error,
  progress, phase, wall_s, started_at, finished_at FROM runs;
DROP TABLE runs;
ALTER TABLE runs_v3 RENAME TO runs;
CREATE INDEX runs_by_status ON runs (status, campaign_id);
)sql",
       true},
  };
  return m;
}

Database open_store(const std::string& path) {
  Database db(path);
  db.migrate(schema_migrations());
  return db;
}

}  // namespace soilcal::store
