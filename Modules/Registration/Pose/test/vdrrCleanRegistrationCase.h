#ifndef vdrrCleanRegistrationCase_h
#define vdrrCleanRegistrationCase_h

// The registration tests' cases: the benchmark's known-answer cases (MakeRegistrationCase) with
// frames of the vessels alone, so that a test's answer depends on the registration, not on noise.

#include "vdrrRegistrationCase.h"

namespace vdrr
{

/** Case `index` with frames of the vessels alone (no anatomy, noise or catheter). */
inline RegistrationCase
CleanRegistrationCase(unsigned index, unsigned views)
{
  RegistrationCaseOptions options;
  options.views = views;
  options.imaging.imaging.anatomy = false;
  options.imaging.imaging.noise = false;
  options.imaging.catheter.enabled = false;
  return MakeRegistrationCase(index, options);
}

} // namespace vdrr

#endif
