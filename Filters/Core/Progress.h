/**
 * @file Progress.h
 * @brief How long work reports how far it is and learns that it should stop.
 */
#ifndef strainmorph_Progress_h
#define strainmorph_Progress_h

#include <functional>

namespace strainmorph
{
/// Called with the fraction (0 to 1) of the work done; returning false aborts the work.
/// An empty callback is never called.
using ProgressCallback = std::function<bool(double)>;
} // namespace strainmorph

#endif
