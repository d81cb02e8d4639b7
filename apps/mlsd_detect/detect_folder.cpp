// mlsd_detect's folder mode (see detect_folder.hpp and mlsd_detect --help).
//
// Guarantees, for runs that are killed and restarted:
// - every output file is written under a temporary name and renamed into place, so an output
//   that exists is complete;
// - the JSON-lines file gets one line per image, appended after the image's files are in place;
//   on restart a partial last line (a kill mid-write) is cut off and images that have their line
//   and their files are skipped, so each image ends with exactly one line.

#include "detect_folder.hpp"
#include "app_utils.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/filesystem.hpp>

#include <algorithm>
#include <cfloat>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>
#include <thread>
#include <vector>
#ifndef _WIN32
#include <unistd.h>
#endif

namespace app {

namespace {

const char* kTempSuffix = ".mlsd-partial";

bool hasImageExtension(const std::string& path)
{
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos)
        return false;
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == "jpg" || ext == "jpeg" || ext == "png" || ext == "webp" || ext == "bmp";
}

// The size a JPEG declares in its frame header (SOF0-SOF15 but DHT, JPG and DAC), without
// decoding it; an empty size where @p bytes are no JPEG or the header is cut short.
cv::Size jpegSize(const std::vector<uchar>& bytes)
{
    if (bytes.size() < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8)
        return cv::Size();
    for (size_t i = 2; i + 9 < bytes.size();)
    {
        if (bytes[i] != 0xFF)
            return cv::Size();
        const uchar marker = bytes[i + 1];
        if (marker == 0xFF)  // fill byte
        {
            i++;
            continue;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7))  // TEM, RSTn: no length follows
        {
            i += 2;
            continue;
        }
        const size_t length = size_t(bytes[i + 2]) << 8 | bytes[i + 3];
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC)
            return cv::Size(bytes[i + 7] << 8 | bytes[i + 8], bytes[i + 5] << 8 | bytes[i + 6]);
        if (marker == 0xD9 || marker == 0xDA || length < 2)  // end of image, start of scan: no frame before
            return cv::Size();
        i += 2 + length;
    }
    return cv::Size();
}

// Reads the image at @p path. With @p reduce, a JPEG whose sides are at least 2, 4 or 8 times
// those of the network input it will be shrunk to (@p input, or with @p keepAspect its longer
// side) is decoded at that fraction k (IMREAD_REDUCED_COLOR_*): @p scale is then k, the full
// image's pixels per decoded pixel, and @p fullSize the size the full decode has (after its EXIF
// orientation, as the decoded image). Otherwise scale is 1 and fullSize the image's size.
cv::Mat readImage(const std::string& path, bool reduce, cv::Size input, bool keepAspect, cv::Size& fullSize, int& scale)
{
    scale = 1;
    cv::Mat image;
    if (!reduce)
    {
        image = cv::imread(path, cv::IMREAD_COLOR);
        fullSize = image.size();
        return image;
    }
    std::ifstream f(path, std::ios::binary);
    const std::vector<uchar> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const cv::Size declared = jpegSize(bytes);
    int k = 1;
    // A declared size beyond what imread decodes (OpenCV's default CV_IO_MAX_IMAGE_PIXELS) is
    // left to the full decode, which refuses it, as without --reduced-decode.
    if (!declared.empty() && !input.empty() && double(declared.width) * declared.height <= double(1 << 30))
    {
        const double ratio = keepAspect ? double(std::max(declared.width, declared.height)) / std::max(input.width, input.height)
                                        : std::min(double(declared.width) / input.width, double(declared.height) / input.height);
        k = ratio >= 8 ? 8 : ratio >= 4 ? 4 : ratio >= 2 ? 2 : 1;
    }
    if (k > 1)
    {
        image = cv::imdecode(bytes, k == 8 ? cv::IMREAD_REDUCED_COLOR_8 : k == 4 ? cv::IMREAD_REDUCED_COLOR_4
                                                                                 : cv::IMREAD_REDUCED_COLOR_2);
        // libjpeg's scaled decode is ceil(side / k); an EXIF orientation may have turned it.
        const cv::Size reduced((declared.width + k - 1) / k, (declared.height + k - 1) / k);
        if (image.size() == reduced)
            fullSize = declared;
        else if (image.size() == cv::Size(reduced.height, reduced.width))
            fullSize = cv::Size(declared.height, declared.width);
        else
            image.release();  // not what the header said: decode it in full below
        if (!image.empty())
        {
            scale = k;
            return image;
        }
    }
    image = bytes.empty() ? cv::Mat() : cv::imdecode(bytes, cv::IMREAD_COLOR);
    fullSize = image.size();
    return image;
}

// Writes @p bytes to @p path through a temporary file in the same folder and a rename.
bool writeAtomically(const std::string& path, const std::vector<uchar>& bytes)
{
    const std::string tmp = path + kTempSuffix;
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        f.close();
        if (!f)
            return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
}

// The value of "image" in a JSON line this tool wrote, or "" when the line is not one of ours.
std::string imageOfLine(const std::string& line)
{
    const std::string head = "{\"image\": \"";
    if (line.compare(0, head.size(), head) != 0 || line.empty() || line.back() != '}')
        return "";
    std::string v;
    for (size_t i = head.size(); i < line.size(); i++)
    {
        const char c = line[i];
        if (c == '"')
            return v;
        if (c == '\\' && i + 1 < line.size())
        {
            const char e = line[++i];
            if (e == 'u' && i + 4 < line.size())
            {
                v += char(std::strtol(line.substr(i + 1, 4).c_str(), nullptr, 16));
                i += 4;
            }
            else
                v += e;
        }
        else
            v += c;
    }
    return "";
}

// Reads the JSON-lines file of an earlier run: the images it holds; a partial last line is cut off.
// Line by line, as a large dataset's file can hold gigabytes; the cut is one truncate(), which a
// kill cannot interrupt half-way, where rewriting the file could leave it empty.
std::set<std::string> resumeJsonLines(const std::string& path)
{
    std::set<std::string> done;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return done;
    std::string line;
    std::streamoff complete = 0;
    while (std::getline(in, line) && !in.eof())  // eof: the last line has no '\n'
    {
        complete += std::streamoff(line.size()) + 1;
        const std::string image = imageOfLine(line);
        if (!image.empty())
            done.insert(image);
    }
    in.clear();
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size > complete)
    {
        std::fprintf(stderr, "%s: %s: dropping a partial last line (%lld bytes) left by an interrupted run\n",
                     toolName().c_str(), path.c_str(), static_cast<long long>(size - complete));
#ifdef _WIN32
        in.seekg(0);
        std::string text(static_cast<size_t>(complete), '\0');
        in.read(&text[0], complete);
        in.close();
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(text.data(), std::streamsize(complete));
        if (!in || !out)
            die("cannot rewrite '" + path + "'");
#else
        if (::truncate(path.c_str(), off_t(complete)) != 0)
            die("cannot cut the partial last line of '" + path + "'");
#endif
    }
    return done;
}

std::string formatEta(double seconds)
{
    char buf[32];
    const long s = long(seconds + 0.5);
    if (s >= 3600)
        std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else
        std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
    return buf;
}

} // namespace

int runFolder(const FolderJob& job)
{
    using Clock = std::chrono::steady_clock;
    // The image list: every file below the input folder with an image extension, sorted so that
    // every run and every shard sees the same order; the output folder (and our temporary files)
    // are left out when they sit inside the input folder.
    std::vector<cv::String> all;
    cv::utils::fs::glob_relative(job.inputDir, "", all, true, false);
    std::sort(all.begin(), all.end());
    const std::string outCanon = cv::utils::fs::canonical(job.outputDir);
    const std::string inCanon = cv::utils::fs::canonical(job.inputDir);
    std::vector<std::string> images;
    size_t ignored = 0;
    for (const cv::String& rel : all)
    {
        const std::string full = cv::utils::fs::join(inCanon, rel);
        if (full.compare(0, outCanon.size() + 1, outCanon + "/") == 0)
            continue;
        if (!hasImageExtension(rel))
        {
            ignored++;
            continue;
        }
        images.push_back(rel);
    }
    std::vector<std::string> shard;  // this shard's images
    for (size_t k = 0; k < images.size(); k++)
        if (int(k % size_t(job.shardCount)) == job.shardIndex)
            shard.push_back(images[k]);

    std::set<std::string> done;
    FILE* jsonl = nullptr;
    if (!job.jsonLines.empty())
    {
        done = resumeJsonLines(job.jsonLines);
        jsonl = std::fopen(job.jsonLines.c_str(), "ab");
        if (!jsonl)
            die("cannot open '" + job.jsonLines + "' for appending");
    }

    auto outputsOf = [&job](const std::string& rel) {
        std::vector<std::string> o;
        const std::string base = cv::utils::fs::join(job.outputDir, rel);
        if (job.draw) o.push_back(base + ".segments.png");
        if (job.lineMap) o.push_back(base + ".linemap.png");
        return o;
    };
    // Resuming: what is complete is skipped (outputs exist only complete, see the top of the file).
    std::vector<std::string> todo;
    size_t skipped = 0;
    for (const std::string& rel : shard)
    {
        bool complete = !jsonl || done.count(rel);
        for (const std::string& o : outputsOf(rel))
        {
            complete = complete && cv::utils::fs::exists(o);
            if (cv::utils::fs::exists(o + kTempSuffix))
                std::remove((o + kTempSuffix).c_str());  // left by an interrupted run
        }
        if (complete)
            skipped++;
        else
            todo.push_back(rel);
    }
    std::fprintf(stderr, "%s: %zu images below %s (shard %d/%d: %zu), %zu already done, %zu to do, %d jobs%s\n",
                 toolName().c_str(), images.size(), job.inputDir.c_str(), job.shardIndex, job.shardCount, shard.size(),
                 skipped, todo.size(), job.jobs, ignored ? (", " + std::to_string(ignored) + " other files ignored").c_str() : "");

    std::atomic<size_t> next(0);
    std::atomic<size_t> processed(0), unreadable(0), undetected(0);
    std::atomic<bool> failed(false);
    std::mutex outMutex;  // the JSON-lines file and stderr
    std::string failure;
    const Clock::time_point start = Clock::now();
    Clock::time_point lastReport = start;

    auto report = [&](bool last) {
        // Called with outMutex held.
        const Clock::time_point now = Clock::now();
        if (!last && now - lastReport < std::chrono::seconds(1))
            return;
        lastReport = now;
        const double secs = std::chrono::duration<double>(now - start).count();
        const size_t n = processed + unreadable + undetected;
        const double rate = secs > 0 ? processed / secs : 0;
        std::fprintf(stderr, "%s: %zu/%zu images, %.2f images/s, ETA %s, %zu unreadable, %zu refused\n", toolName().c_str(),
                     n, todo.size(), rate, rate > 0 ? formatEta((todo.size() - n) / rate).c_str() : "-", size_t(unreadable),
                     size_t(undetected));
    };

    auto worker = [&]() {
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd;
        try
        {
            lsd = cv::mlsd::createLineSegmentDetector(job.model, job.params);
        }
        catch (const cv::Exception& e)
        {
            std::lock_guard<std::mutex> lock(outMutex);
            failed = true;
            failure = e.err;
            return;
        }
        cv::mlsd::LineSegmentDetector::Params params = job.params;
        // The network input a reduced decode is measured against; per image (unknown here) with
        // the ControlNet sizing, which then never reduces.
        const cv::Size input = job.controlNetSize ? cv::Size()
                             : params.inputSize.empty() ? lsd->getInputSize() : params.inputSize;
        for (size_t k; !failed && (k = next++) < todo.size();)
        {
            const std::string& rel = todo[k];
            const std::string path = cv::utils::fs::join(job.inputDir, rel);
            cv::Size fullSize;
            int scale = 1;
            cv::Mat image = readImage(path, job.reducedDecode, input, params.keepAspectRatio, fullSize, scale);
            if (image.empty())
            {
                std::lock_guard<std::mutex> lock(outMutex);
                unreadable++;
                std::fprintf(stderr, "%s: cannot read image '%s' (skipped)\n", toolName().c_str(), path.c_str());
                continue;
            }
            std::string line;
            std::vector<cv::Vec4f> lines;
            std::vector<float> scores;
            std::vector<std::vector<cv::Point>> squares;
            std::vector<float> squareScores;
            try
            {
                if (job.controlNetSize)
                {
                    params.inputSize = cv::mlsd::controlNetInputSize(image.size());
                    lsd->setParams(params);
                }
                lsd->detectWithScores(image, lines, scores);
                if (job.squares)
                    lsd->detectSquares(image, squares, squareScores, cv::noArray(), cv::noArray(), job.squareParams);
            }
            catch (const cv::Exception& e)
            {
                // One image the detector refuses stops nothing: it is reported and counted, the
                // run goes on and ends with a failure status (its outputs were never written).
                std::lock_guard<std::mutex> lock(outMutex);
                undetected++;
                std::fprintf(stderr, "%s: cannot detect in '%s': %s (skipped)\n", toolName().c_str(), path.c_str(),
                             e.err.c_str());
                continue;
            }
            catch (const std::exception& e)
            {
                // Anything else (out of memory) is the machine's, not the image's: the run stops.
                std::lock_guard<std::mutex> lock(outMutex);
                failed = true;
                failure = path + ": " + e.what();
                return;
            }
            try
            {
                // A reduced decode: the drawn image stays at the decoded size, the lines, squares,
                // line map and JSON are the full image's (decoded pixel i covers full pixels
                // [scale i, scale (i + 1)), the last one fewer where a side is no multiple).
                std::vector<cv::Vec4f> fullLines = lines;
                std::vector<std::vector<cv::Point>> fullSquares = squares;
                if (scale > 1)
                {
                    // Clipped segments stay inside the full image; unclipped ones are only scaled.
                    const float W = params.clipToImage ? float(fullSize.width) : FLT_MAX;
                    const float H = params.clipToImage ? float(fullSize.height) : FLT_MAX;
                    auto x = [&](float v) { return std::min(v * scale, W); };
                    auto y = [&](float v) { return std::min(v * scale, H); };
                    for (cv::Vec4f& l : fullLines)
                        l = cv::Vec4f(x(l[0]), y(l[1]), x(l[2]), y(l[3]));
                    for (std::vector<cv::Point>& q : fullSquares)
                        for (cv::Point& c : q)
                            c = cv::Point(std::min(c.x * scale, fullSize.width - 1), std::min(c.y * scale, fullSize.height - 1));
                }

                const std::vector<std::string> outs = outputsOf(rel);
                size_t o = 0;
                std::vector<uchar> bytes;
                if (job.draw)
                {
                    cv::Mat canvas = image.clone();
                    lsd->drawSegments(canvas, lines);
                    drawSquares(canvas, squares, 1);
                    cv::imencode(".png", canvas, bytes);
                    cv::utils::fs::createDirectories(cv::utils::fs::getParent(outs[o]));
                    if (!writeAtomically(outs[o++], bytes))
                        throw std::runtime_error("cannot write '" + outs[o - 1] + "'");
                }
                if (job.lineMap)
                {
                    cv::Mat map;
                    cv::mlsd::drawLineMap(fullSize, fullLines, map);
                    cv::imencode(".png", map, bytes);
                    cv::utils::fs::createDirectories(cv::utils::fs::getParent(outs[o]));
                    if (!writeAtomically(outs[o++], bytes))
                        throw std::runtime_error("cannot write '" + outs[o - 1] + "'");
                }
                if (jsonl && !done.count(rel))
                {
                    line = "{\"image\": " + jsonString(rel) + ", \"width\": " + std::to_string(fullSize.width) +
                           ", \"height\": " + std::to_string(fullSize.height) + ", " + linesJson(fullLines, scores, true);
                    if (job.squares)
                        line += ", " + squaresJson(fullSquares, squareScores);
                    line += "}\n";
                }
            }
            catch (const std::exception& e)
            {
                std::lock_guard<std::mutex> lock(outMutex);
                failed = true;
                failure = path + ": " + e.what();
                return;
            }
            std::lock_guard<std::mutex> lock(outMutex);
            if (!line.empty())
            {
                // One write per line, flushed at once: a kill leaves at most the last line partial.
                if (std::fwrite(line.data(), 1, line.size(), jsonl) != line.size() || std::fflush(jsonl) != 0)
                {
                    failed = true;
                    failure = "writing '" + job.jsonLines + "' failed";
                    return;
                }
            }
            processed++;
            report(false);
        }
    };

    std::vector<std::thread> threads;
    for (int t = 0; t < job.jobs; t++)
        threads.emplace_back(worker);
    for (std::thread& t : threads)
        t.join();
    if (jsonl)
        std::fclose(jsonl);
    if (failed)
        die(failure);
    report(true);
    std::fprintf(stderr, "%s: done: %zu processed, %zu skipped as complete, %zu unreadable%s\n", toolName().c_str(),
                 size_t(processed), skipped, size_t(unreadable),
                 undetected ? (", " + std::to_string(size_t(undetected)) + " refused by the detector").c_str() : "");
    return undetected ? 1 : 0;
}

} // namespace app
