// What the client needs to know about its terminal: whether stdout is one (progress bars are drawn
// only then) and how wide it is.
#pragma once

namespace wgclient {

bool stdout_is_terminal();
// Columns of the terminal on stdout; 80 when unknown.
int terminal_width();

}  // namespace wgclient
