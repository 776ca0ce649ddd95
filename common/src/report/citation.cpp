#include "wetgran/report/citation.h"

#include <nlohmann/json.hpp>

#include "wetgran/support/provenance.h"

namespace wetgran::report {

std::string paper_bibtex() {
  return "@article{Rahbari2015ArrestStress,\n"
         "  author  = {Ebrahimnazhad Rahbari, S. H. and Brinkmann, M. and Vollmer, J.},\n"
         "  title   = {Arrest stress of uniformly sheared wet granular matter},\n"
         "  journal = {Physical Review E},\n"
         "  volume  = {91},\n"
         "  pages   = {062201},\n"
         "  year    = {2015},\n"
         "  doi     = {10.1103/PhysRevE.91.062201}\n"
         "}\n";
}

// Set by common/CMakeLists.txt on this file.
#ifndef WG_PROGRAM_VERSION
#define WG_PROGRAM_VERSION "unknown"
#endif
#ifndef WG_RELEASE_YEAR
#define WG_RELEASE_YEAR "unknown"
#endif

// The software's version is the programs' (wgsim, wgserverd, wgclient --version); the engine version, which
// every result records and which changes whenever the same parameters would give other numbers, is named in
// the note as the one to quote beside results.
std::string software_bibtex() {
  const nlohmann::json p = build_provenance();
  const std::string engine = p["engine_version"].get<std::string>();
  const std::string commit = p["build"]["commit"].get<std::string>();
  return "@software{wetgran,\n"
         "  author  = {{The wetgran developers}},\n"
         "  title   = {wetgran: a simulation service for the rheology of wet granular matter},\n"
         "  year    = {" WG_RELEASE_YEAR "},\n"
         "  version = {" WG_PROGRAM_VERSION "},\n"
         "  note    = {programs version " WG_PROGRAM_VERSION ", engine version " + engine +
         " (the results' engine_version), build " + commit + "; model and analysis of Rahbari, Brinkmann and Vollmer, Phys. Rev. E 91, 062201 (2015)}\n"
         "}\n";
}

}  // namespace wetgran::report
