// What to cite for results of this software: the paper whose model and analysis it implements, and the
// software itself (its engine version and build), as BibTeX (wgclient cite; docs/client.md).
#pragma once

#include <string>

namespace wetgran::report {

// The BibTeX entry of Rahbari, Brinkmann & Vollmer, Phys. Rev. E 91, 062201 (2015).
std::string paper_bibtex();
// The BibTeX entry of wetgran: the engine version and the build commit of this program (results record the
// version that made them in provenance.engine_version: cite that one).
std::string software_bibtex();

}  // namespace wetgran::report
