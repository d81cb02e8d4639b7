// Small helpers the command-line samples share: one-line failures, number parsing, JSON strings.

#ifndef MLSD_SAMPLE_UTILS_HPP
#define MLSD_SAMPLE_UTILS_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace sample {

//! Name printed before every message ("mlsd_detect", ...); set once in main().
inline std::string& toolName()
{
    static std::string name = "mlsd";
    return name;
}

//! One line on stderr, then exit: 1 for bad input or failures, 2 for bad usage.
[[noreturn]] inline void die(const std::string& msg, int code = 1)
{
    // One line, whatever the message: OpenCV's nested errors span several.
    std::string line;
    for (char c : msg)
        line += (c == '\n' || c == '\r') ? ' ' : c;
    std::cerr << toolName() << ": " << line << std::endl;
    std::exit(code);
}

//! Before a tool's work: OpenCV's own log silenced (failures are reported in one line, its
//! warnings would only repeat them), and cv::setNumThreads(@p threads) when it is >= 0.
inline void quietOpenCV(int threads)
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    if (threads >= 0)
        cv::setNumThreads(threads);
}

//! The image at @p path as BGR, or exit with a one-line message.
inline cv::Mat readImageOrDie(const std::string& path)
{
    cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty())
        die("cannot read image '" + path + "'");
    return image;
}

inline double parseNumber(const std::string& flag, const std::string& v)
{
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0')
        die("bad value '" + v + "' for " + flag + " (expected a number)", 2);
    return d;
}

//! Walks argv: `while (args.next()) { if (args.flag() == "--x") x = args.value(); ... }`, with the
//! usage errors (a flag without its value, a value that is not a number) reported in one line.
class Args
{
public:
    Args(int argc, char** argv) : argc_(argc), argv_(argv) {}
    bool next()
    {
        if (++i_ >= argc_) return false;
        flag_ = argv_[i_];
        return true;
    }
    const std::string& flag() const { return flag_; }
    std::string value()
    {
        if (i_ + 1 >= argc_) die("missing value for " + flag_, 2);
        return argv_[++i_];
    }
    double number() { return parseNumber(flag_, value()); }
    //! Whether the flag is followed by a value (an argument not starting with "--"), for flags
    //! whose value is optional.
    bool hasValue() const { return i_ + 1 < argc_ && std::string(argv_[i_ + 1]).compare(0, 2, "--") != 0; }

private:
    int argc_;
    char** argv_;
    int i_ = 0;
    std::string flag_;
};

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

//! Draws the first @p count quadrilaterals: the best in green, 3 px, the others in yellow, 1 px.
inline void drawSquares(cv::Mat& canvas, const std::vector<std::vector<cv::Point>>& squares, size_t count)
{
    for (size_t k = std::min(count, squares.size()); k-- > 0;)
        cv::polylines(canvas, std::vector<std::vector<cv::Point>>{squares[k]}, true,
                      k == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 255, 255), k == 0 ? 3 : 1, cv::LINE_AA);
}

} // namespace sample

#endif
