// mlsd_detect's folder mode: a folder tree of images through N detectors, resumable and shardable.

#ifndef MLSD_DETECT_FOLDER_HPP
#define MLSD_DETECT_FOLDER_HPP

#include <opencv2/mlsd.hpp>

#include <string>

namespace app {

//! What one run of the folder mode does (set from mlsd_detect's flags).
struct FolderJob
{
    std::string model;
    std::string inputDir, outputDir;
    std::string jsonLines;           //!< append one JSON line per image here ("" = none)
    int jobs = 1;                    //!< detectors, one thread each
    int shardIndex = 0, shardCount = 1;  //!< take every shardCount-th image, starting at shardIndex
    bool draw = true;                //!< write <rel>.segments.png (segments drawn on the image)
    bool lineMap = false;            //!< write <rel>.linemap.png (cv::mlsd::drawLineMap)
    bool squares = false;            //!< also the squares mode: its best square drawn, all in the JSON line
    bool controlNetSize = false;     //!< each image's input size from cv::mlsd::controlNetInputSize
    bool reducedDecode = false;      //!< JPEGs at least 2x/4x/8x the network input decoded at 1/2, 1/4, 1/8
    cv::mlsd::LineSegmentDetector::Params params;
    cv::mlsd::SquareParams squareParams;  //!< the squares mode's (official list with --preset official)
};

//! Runs @p job; returns the process exit code (0 also when some files could not be read: those
//! are reported on stderr and counted; 1 when an output cannot be written, which stops the run,
//! or when the detector refused an image, which does not: every other image is processed).
int runFolder(const FolderJob& job);

} // namespace app

#endif
