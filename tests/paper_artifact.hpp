#pragma once
// The paper's site (sites/mason_wall.yaml), compiled once per test program, or once per ctest
// run: ctest runs every test in a process of its own, so the programs that use it most read the
// artifact the fixture PaperArtifact.Compile wrote with `boomgov compile` (tests/CMakeLists.txt,
// BOOMGOV_PAPER_ARTIFACT). The file is used only when it is newer than this program and the
// site (else this program compiles the site itself, as before); the round trip through the file
// is exact (tests/test_artifact.cpp, RoundTripKeepsEveryConstraintExactly, compiles in-process).
// A program that does not link the compiler (BOOMGOV_PAPER_ARTIFACT_ONLY: a runtime or simulator
// test, tests/CMakeLists.txt) has the file only: run outside ctest, it asks for the fixture first.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#ifndef BOOMGOV_PAPER_ARTIFACT_ONLY
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#endif
#include "boomgov/simulation/compiled_site.hpp"

namespace boomgov::testing {

inline const CompiledSite& paper_site() {
  static const CompiledSite compiled = [] {
    const std::string site = std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml";
#ifdef BOOMGOV_PAPER_ARTIFACT
    namespace fs = std::filesystem;
    std::error_code e1, e2, e3;
    const auto written = fs::last_write_time(BOOMGOV_PAPER_ARTIFACT, e1);
    const bool fresh = !e1 && written >= fs::last_write_time("/proc/self/exe", e2) && written >= fs::last_write_time(site, e3);
    CompiledSite loaded;
    std::string error;
    if (fresh && !e2 && !e3 && load_compiled_site(BOOMGOV_PAPER_ARTIFACT, loaded, error)) return loaded;
#endif
#ifdef BOOMGOV_PAPER_ARTIFACT_ONLY
    throw std::runtime_error(std::string(BOOMGOV_PAPER_ARTIFACT) + ": missing, unreadable or older than this program or the site (" +
                             (error.empty() ? "not read" : error) + "): run the test through ctest, whose fixture " +
                             "PaperArtifact.Compile writes it, or `ctest -R PaperArtifact.Compile` first");
#else
    CompileReport report;
    return compile_site(load_site(site), report);
#endif
  }();
  return compiled;
}
inline const Artifact& paper_artifact() { return paper_site().artifact; }

#ifndef BOOMGOV_PAPER_ARTIFACT_ONLY
// The paper's site with the paper's own Lyapunov scheme (compiler.lyapunov: design_pitch): one P
// per constraint designed at 60 deg, no tables; what tests of the constraints' own P use.
inline const CompiledSite& design_pitch_paper_site() {
  static const CompiledSite compiled = [] {
    Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
    site.compiler.pitch_table = false;
    CompileReport report;
    return compile_site(site, report);
  }();
  return compiled;
}
#endif

}  // namespace boomgov::testing
