// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#ifndef OPENCV_MLSD_PRECOMP_HPP
#define OPENCV_MLSD_PRECOMP_HPP

#include "opencv2/mlsd.hpp"
#include <opencv2/core/utils/trace.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "mlsd_stages.hpp"

#endif
