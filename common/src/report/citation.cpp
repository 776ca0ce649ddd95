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

std::string software_bibtex() {
  const nlohmann::json p = build_provenance();
  const std::string version = p["engine_version"].get<std::string>();
  const std::string commit = p["build"]["commit"].get<std::string>();
  return "@software{wetgran,\n"
         "  title   = {wetgran: a simulation service for the rheology of wet granular matter},\n"
         "  version = {" + version + "},\n"
         "  note    = {engine version " + version + ", build " + commit +
         "; model and analysis of Rahbari, Brinkmann and Vollmer, Phys. Rev. E 91, 062201 (2015)}\n"
         "}\n";
}

}  // namespace wetgran::report
