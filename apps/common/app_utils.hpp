// What the command-line tools share besides the command line (command_line.hpp): reading an
// image, OpenCV's log, the precision names, JSON strings, drawing squares.

#ifndef MLSD_APP_UTILS_HPP
#define MLSD_APP_UTILS_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>
#include "opencv2/mlsd.hpp"
#include "command_line.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace app {

//! Before a tool's work: OpenCV's own log silenced (failures are reported in one line, its
//! warnings would only repeat them), and cv::setNumThreads(@p threads) when it is >= 0.
inline void quietOpenCV(int threads)
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    if (threads >= 0)
        cv::setNumThreads(threads);
}

//! What --precision takes: LineSegmentDetector::Precision by the names the tools give them.
const char* const kPrecisionNames[] = {"fp32", "int16", "bf16", "int8"};
const int kPrecisionCount = int(sizeof(kPrecisionNames) / sizeof(kPrecisionNames[0]));

//! Params::precision for --precision @p name, or exit 2 with a one-line message.
inline int precisionNamed(const std::string& name)
{
    for (int i = 0; i < kPrecisionCount; i++)
        if (name == kPrecisionNames[i])
            return i;
    die("unknown precision '" + name + "' (known: fp32, int16, bf16, int8)", 2);
    return 0;
}

//! The --precision name of Params::precision @p precision.
inline const char* precisionName(int precision)
{
    return precision >= 0 && precision < kPrecisionCount ? kPrecisionNames[precision] : "unknown";
}

//! The image at @p path as BGR, or exit with a one-line message.
inline cv::Mat readImageOrDie(const std::string& path)
{
    cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty())
        die("cannot read image '" + path + "'");
    return image;
}

inline std::string jsonString(const std::string& s)
{
    std::string r = "\"";
    for (char c : s)
    {
        if (c == '"' || c == '\\') { r += '\\'; r += c; }
        else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof(b), "\\u%04x", c); r += b; }
        else r += c;
    }
    return r + "\"";
}

//! `"lines": [[x1, y1, x2, y2, score], ...]` (image px, 4 decimals; score 6), or with
//! @p separateScores `"lines": [[x1, y1, x2, y2], ...], "scores": [...]`.
inline std::string linesJson(const std::vector<cv::Vec4f>& lines, const std::vector<float>& scores,
                             bool separateScores = false)
{
    std::string r = "\"lines\": [", s = "\"scores\": [";
    char buf[160];
    for (size_t k = 0; k < lines.size(); k++)
    {
        std::snprintf(buf, sizeof(buf), "%s[%.4f, %.4f, %.4f, %.4f", k ? ", " : "", lines[k][0], lines[k][1],
                      lines[k][2], lines[k][3]);
        r += buf;
        std::snprintf(buf, sizeof(buf), "%s%.6f", separateScores ? (k ? ", " : "") : ", ", scores[k]);
        (separateScores ? s : r) += buf;
        r += "]";
    }
    return separateScores ? r + "], " + s + "]" : r + "]";
}

//! `"squares": [[[x,y],[x,y],[x,y],[x,y]], ...], "square_scores": [...]`, best first.
inline std::string squaresJson(const std::vector<std::vector<cv::Point>>& squares, const std::vector<float>& scores)
{
    std::string r = "\"squares\": [", s = "\"square_scores\": [";
    char buf[96];
    for (size_t k = 0; k < squares.size(); k++)
    {
        r += k ? ", [" : "[";
        for (size_t c = 0; c < squares[k].size(); c++)
        {
            std::snprintf(buf, sizeof(buf), "%s[%d, %d]", c ? ", " : "", squares[k][c].x, squares[k][c].y);
            r += buf;
        }
        r += "]";
        std::snprintf(buf, sizeof(buf), "%s%.6f", k ? ", " : "", scores[k]);
        s += buf;
    }
    return r + "], " + s + "]";
}

//! Draws the first @p count squares: the best in green, 3 px, the others in yellow, 1 px.
inline void drawSquares(cv::Mat& canvas, const std::vector<std::vector<cv::Point>>& squares, size_t count)
{
    for (size_t k = std::min(count, squares.size()); k-- > 0;)
        cv::polylines(canvas, std::vector<std::vector<cv::Point>>{squares[k]}, true,
                      k == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 255, 255), k == 0 ? 3 : 1, cv::LINE_AA);
}

} // namespace app

#endif
