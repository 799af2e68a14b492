#pragma once
// The exit statuses of every boomgov command, one table (docs/formats.md, "Exit codes"; the
// README). Commands end with these only: main.cpp maps errors to them, a command that finished
// with a finding throws ExitStatus{code}.

namespace boomgov::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternalError = 1,  // an unexpected failure (a bug, or out of memory): one line on stderr
  kExitBadInput = 2,       // bad input, bad usage or an unwritable output: one line, nothing written
  kExitIntrusion = 3,      // verify: a sample of the trajectory enters an obstacle or the ground
  kExitLimitBroken = 3,    // run: the simulated run broke a limit (the report is written)
  kExitNotCertified = 4,   // verify: no intrusion at the samples, but they cannot vouch for the motion
                           // between them, or the angles contradict the recorded load position
  kExitPlantFailed = 4,    // run: the plant left its model's domain (the report is written)
};

}  // namespace boomgov::cli
