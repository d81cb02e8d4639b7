// The command line of the tools (apps/) and samples (samples/): one-line failures, strict numbers,
// and app::CommandLine, cv::CommandLineParser with what it does not do put in front of it.

#ifndef MLSD_COMMAND_LINE_HPP
#define MLSD_COMMAND_LINE_HPP

#include <opencv2/core.hpp>

#include <algorithm>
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

inline double parseNumber(const std::string& flag, const std::string& v)
{
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0')
        die("bad value '" + v + "' for " + flag + " (expected a number)", 2);
    return d;
}

//! cv::CommandLineParser, with what it does not do put in front of it. The parser reads
//! "--key=value" only (a "--key value" would make the key "true" and the value a stray argument),
//! ignores keys it does not know, and reads numbers leniently ("12abc" is 12); the tools have
//! always taken "--key value" and refused unknown or malformed arguments. So here:
//!  - "--key value" becomes "--key=value" for every key that takes a value (both forms work);
//!  - a key whose default in @p keys is "false" is a switch: it takes no value, or "=true" /
//!    "=false"; keys named in @p optionalValue take a value only when the next argument does not
//!    start with "--";
//!  - positional arguments are taken for the keys named "@..." (in their order), no more;
//!  - an unknown key, a stray argument, a missing value or a value that is not a number ends the
//!    program with a one-line message and exit status 2; --help prints the parser's message.
class CommandLine
{
public:
    CommandLine(int argc, char** argv, const std::string& keys, const std::string& about,
                const std::vector<std::string>& optionalValue = {})
    {
        readKeys(keys);
        std::vector<std::string> args(1, argc > 0 ? argv[0] : toolName().c_str());
        int positional = 0;
        for (int i = 1; i < argc; i++)
        {
            const std::string a = argv[i];
            const bool dashes = a.size() > 1 && a[0] == '-';
            if (!dashes)
            {
                if (++positional > positionals_)
                    die("unexpected argument '" + a + "' (see --help)", 2);
                args.push_back(a);
                continue;
            }
            const size_t start = a.compare(0, 2, "--") == 0 ? 2 : 1, eq = a.find('=');
            const std::string key = a.substr(start, eq == std::string::npos ? std::string::npos : eq - start);
            if (!canonical_.count(key))
                die("unknown argument '" + a + "' (see --help)", 2);
            const bool optional = std::find(optionalValue.begin(), optionalValue.end(), key) != optionalValue.end();
            if (switches_.count(key))
            {
                const std::string v = eq == std::string::npos ? "true" : a.substr(eq + 1);
                if (v != "true" && v != "false")
                    die("bad value '" + v + "' for --" + key + " (a switch: give it alone, or =true / =false)", 2);
                if (v == "true")
                {
                    given_.insert(canonical_.at(key));
                    args.push_back("--" + key);
                }
                continue;
            }
            given_.insert(canonical_.at(key));
            if (eq != std::string::npos)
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
        try
        {
            parser_.reset(new cv::CommandLineParser(int(ptrs.size()), ptrs.data(), keys));
        }
        catch (const cv::Exception& e)
        {
            die("the program's own keys do not parse: " + e.err, 2);  // a '{', '}' or '|' in a help text
        }
        parser_->about(about);
        if (has("help"))
        {
            parser_->printMessage();
            std::exit(0);
        }
    }

    //! Whether @p key (any of its names) is on the command line (a switch: given and not =false).
    bool has(const std::string& key) const
    {
        const auto name = canonical_.find(key);
        return name != canonical_.end() && given_.count(name->second);
    }
    //! The key's value: its default from the keys when it is not given, "" for an optional value
    //! given without one. Positional keys by their "@name".
    std::string text(const std::string& key) const { return parser_->get<std::string>(key); }
    //! The value as a number: all of it, or the program ends (exit 2).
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
            std::string def = bar == std::string::npos ? std::string() : entry.substr(bar + 1, bar2 - bar - 1);
            def.erase(0, def.find_first_not_of(' '));
            def.erase(def.find_last_not_of(' ') + 1);
            for (const std::string& n : names)
            {
                if (n[0] == '@')
                {
                    positionals_++;
                    continue;
                }
                canonical_[n] = names[0];  // "help h": -h and --help are one key
                if (def == "false")
                    switches_.insert(n);
            }
        }
    }

    std::map<std::string, std::string> canonical_;  // every name of a key -> its first name
    std::set<std::string> switches_;
    int positionals_ = 0;
    std::set<std::string> given_;  // first names of the keys on the command line
    std::unique_ptr<cv::CommandLineParser> parser_;
};

} // namespace app

#endif
