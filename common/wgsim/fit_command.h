// `wgsim fit FILE... [--filter amplitude|local] [--threshold 0.3] [--window] [--table] [--bootstrap N]
// [--skip-sparse] [--bands | --critical | --universality]`: the arrest-stress fit of wgsim result files,
// offline (docs/analysis.md); with --bands only the shear-band probabilities (the GET /v1/shear-bands
// document), no fit; with --critical or --universality the critical-force analysis of cosine runs
// (critical_command.h). A cosine result given to the shear fit is a usage error that names --critical.
// argv[0] is "fit". Prints one Fit document on stdout (a JSON array when the files hold several
// (phi, eps, L) points) and, with --table, a short human summary on stderr, so stdout stays JSON.
// Exit codes: 0 ok, 1 a file could not be read or a point could not be fitted, 2 bad usage.
#pragma once

int wgsim_fit_main(int argc, char** argv);
