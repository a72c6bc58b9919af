#pragma once
/// What determines a run's numbers besides its parameters, test and seed: the binary (commit,
/// compiler, target ISA, FMA contraction), the CPU and C library it ran on, the engine's thread
/// count and the attempt. Stored with every result, so two runs that differ can be told apart
/// (docs/REPRODUCIBILITY.md says which of these change the bits).

#include <nlohmann/json.hpp>

namespace soilcal::service {

/// {binary: {version, commit, compiler, march, fp_contract}, cpu: {vendor, family, model,
///  stepping, model_name, isa}, glibc, threads, attempt}
nlohmann::json run_provenance(int threads, int attempt);

}  // namespace soilcal::service
