#ifndef vdrrRegistrationBench_h
#define vdrrRegistrationBench_h

// `vdrr-bench registration`: registration on known-answer cases (vdrrRegistrationCase.h) made by
// the toolkit's own default angiograms, with random start offsets; the success rate, the mTRE
// distribution and the time per registration, one and two views.

#include "vdrrPoseRegistration.h"

#include <string>
#include <vector>

struct RegistrationBenchOptions
{
  unsigned cases = 50;
  /** Case indices to run instead of 0 … cases − 1 (to look again at one case of a run). */
  std::vector<unsigned> only;
  std::vector<unsigned> viewCounts { 2, 1 };
  std::string output;    ///< directory for registration.csv and registration.md
  unsigned overlays = 2; ///< cases whose before/after overlays are written
  bool scale = false;
  /** Frames of the vessels alone: no anatomy, no noise, no catheter (the metric's own floor). */
  bool clean = false;
  unsigned seed = 1;
  /** PoseRegistrationOptions::imageIterations (0: no image stage, for a comparison). */
  unsigned imageIterations = vdrr::PoseRegistrationOptions().imageIterations;
};

int RunRegistrationBench(const RegistrationBenchOptions & options);

#endif
