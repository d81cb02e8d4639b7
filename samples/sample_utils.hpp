// Small helpers the command-line samples share: one-line failures, number parsing, JSON strings.

#ifndef MLSD_SAMPLE_UTILS_HPP
#define MLSD_SAMPLE_UTILS_HPP

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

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

} // namespace sample

#endif
