#include "service/exec/run_provenance.hpp"

#include <gnu/libc-version.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "core/contact/contact_kernels.hpp"
#include "service/build_info.hpp"

#ifndef SOILCAL_MARCH
#define SOILCAL_MARCH ""
#endif

namespace soilcal::service {
using nlohmann::json;
namespace {

// The first processor's block of /proc/cpuinfo: identity and the ISA extensions that change
// which instructions the C library's math functions dispatch to.
json cpu_identity() {
  json cpu = json::object();
  std::ifstream in("/proc/cpuinfo");
  static const std::set<std::string> wanted{"sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl"};
  for (std::string line; std::getline(in, line) && !line.empty();) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, line.find_last_not_of(" \t", colon - 1) + 1);
    const std::string value = colon + 2 <= line.size() ? line.substr(colon + 2) : "";
    if (key == "vendor_id") cpu["vendor"] = value;
    else if (key == "cpu family") cpu["family"] = value;
    else if (key == "model") cpu["model"] = value;
    else if (key == "stepping") cpu["stepping"] = value;
    else if (key == "model name") cpu["model_name"] = value;
    else if (key == "flags") {
      json isa = json::array();
      std::istringstream flags(value);
      for (std::string f; flags >> f;)
        if (wanted.count(f)) isa.push_back(f);
      cpu["isa"] = isa;
    }
  }
  return cpu;
}

}  // namespace

json run_provenance(int threads, int attempt) {
  static const json binary{{"version", kVersion},    {"commit", kGitCommit},  {"compiler", std::string(__VERSION__)},
                           {"march", SOILCAL_MARCH}, {"fp_contract", "fast"}, {"contact_kernel_fp_contract", "off"}};
  static const json cpu = cpu_identity();
  // the contact kernel that ran (contact_kernels.hpp): both give the same bits, recorded to show it
  return {{"binary", binary},
          {"cpu", cpu},
          {"glibc", gnu_get_libc_version()},
          {"contact_kernel", std::string(core::contact_kernel_name(core::active_contact_kernel()))},
          {"threads", threads},
          {"attempt", attempt}};
}

}  // namespace soilcal::service
