// What the command-line tools share: one-line failures, the command line, JSON strings, drawing.

#ifndef MLSD_APP_UTILS_HPP
#define MLSD_APP_UTILS_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace app {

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

//! The tools' command line: cv::CommandLineParser, with what it does not do added in front of
//! it. The parser reads "--key=value" only (a "--key value" would make the key "true" and the
//! value a stray argument), does not refuse keys it does not know, and parses numbers leniently
//! ("12abc" reads as 12); the tools have always taken "--key value" and refused unknown or
//! malformed arguments, so here
//!  - "--key value" becomes "--key=value" for every key that takes a value (both forms work);
//!  - a key whose default in @p keys is "false" is a switch and takes no value; keys named in
//!    @p optionalValue take a value only when the next argument does not start with "--";
//!  - an unknown key, a stray argument, a missing value or a value that is not a number ends the
//!    tool with a one-line message and exit status 2; --help prints the parser's message.
class CommandLine
{
public:
    CommandLine(int argc, char** argv, const std::string& keys, const std::string& about,
                const std::vector<std::string>& optionalValue = {})
    {
        readKeys(keys);
        std::vector<std::string> args(1, argc > 0 ? argv[0] : toolName().c_str());
        for (int i = 1; i < argc; i++)
        {
            const std::string a = argv[i];
            const size_t eq = a.find('=');
            const std::string key = a.compare(0, 2, "--") == 0 ? a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2)
                                  : a.size() > 1 && a[0] == '-' ? a.substr(1, eq == std::string::npos ? std::string::npos : eq - 1)
                                  : std::string();
            if (key.empty())
                die("unexpected argument '" + a + "' (see --help)", 2);
            if (!known(key))
                die("unknown argument '" + a + "' (see --help)", 2);
            given_.push_back(key);
            const bool optional = std::find(optionalValue.begin(), optionalValue.end(), key) != optionalValue.end();
            if (eq != std::string::npos || switches_.count(key))
                args.push_back(a);
            else if (optional && (i + 1 >= argc || std::string(argv[i + 1]).compare(0, 2, "--") == 0))
                args.push_back("--" + key + "=");
            else if (i + 1 < argc)
                args.push_back("--" + key + "=" + argv[++i]);
            else
                die("missing value for " + a, 2);
        }
        std::vector<const char*> ptrs;
        for (const std::string& a : args)
            ptrs.push_back(a.c_str());
        parser_.reset(new cv::CommandLineParser(int(ptrs.size()), ptrs.data(), keys));
        parser_->about(about);
        if (has("help"))
        {
            parser_->printMessage();
            std::exit(0);
        }
    }

    //! Whether @p key (any of its names) is on the command line.
    bool has(const std::string& key) const
    {
        for (const std::string& name : given_)
            if (sameKey(name, key))
                return true;
        return false;
    }
    //! The key's value: its default from the keys when it is not given, "" for an optional
    //! value given without one.
    std::string text(const std::string& key) const { return parser_->get<std::string>(key); }
    //! The value as a number: all of it, or the tool ends (exit 2).
    double number(const std::string& key) const { return parseNumber("--" + key, text(key)); }

private:
    void readKeys(const std::string& keys)
    {
        for (size_t open = keys.find('{'); open != std::string::npos; open = keys.find('{', open + 1))
        {
            const size_t close = keys.find('}', open);
            const std::string entry = keys.substr(open + 1, close - open - 1);
            const size_t bar = entry.find('|'), bar2 = entry.find('|', bar + 1);
            std::vector<std::string> names;
            std::istringstream in(entry.substr(0, bar));
            for (std::string n; in >> n;)
                names.push_back(n);
            std::string def = entry.substr(bar + 1, bar2 - bar - 1);
            def.erase(0, def.find_first_not_of(' '));
            def.erase(def.find_last_not_of(' ') + 1);
            for (const std::string& n : names)
            {
                aliases_[n] = names;
                if (def == "false")
                    switches_.insert(n);
            }
        }
    }
    bool known(const std::string& key) const { return aliases_.count(key) != 0; }
    bool sameKey(const std::string& a, const std::string& b) const
    {
        const auto it = aliases_.find(a);
        return a == b || (it != aliases_.end() && std::find(it->second.begin(), it->second.end(), b) != it->second.end());
    }

    std::map<std::string, std::vector<std::string>> aliases_;
    std::set<std::string> switches_;
    std::vector<std::string> given_;
    std::unique_ptr<cv::CommandLineParser> parser_;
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

//! Draws the first @p count squares: the best in green, 3 px, the others in yellow, 1 px.
inline void drawSquares(cv::Mat& canvas, const std::vector<std::vector<cv::Point>>& squares, size_t count)
{
    for (size_t k = std::min(count, squares.size()); k-- > 0;)
        cv::polylines(canvas, std::vector<std::vector<cv::Point>>{squares[k]}, true,
                      k == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 255, 255), k == 0 ? 3 : 1, cv::LINE_AA);
}

} // namespace app

#endif
