// mlsd_eval --repeatability: the protocol and the figures are described in repeatability.hpp.

#include "repeatability.hpp"
#include "app_utils.hpp"
#include "view_pairs.hpp"

#include <opencv2/mlsd.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#ifdef MLSD_WITH_XIMGPROC
#include <opencv2/ximgproc/fast_line_detector.hpp>
#endif

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>
#include <unistd.h>

namespace repeatability {

using app::die;
using app::mapPoint;
using app::randomHomography;

const char* const kKeys =
    "{repeatability   | false   | instead of sAP: repeatability and localisation of the segments between an image and a random homography of it (SOLD2 and DeepLSD's protocol), with --images and one of --model, --method }"
    "{pairs           | 1       | repeatability: homographies per image }"
    "{seed            | 0       | repeatability: seed of the homographies }"
    "{limit           | 0       | repeatability: at most N images (0: all) }"
    "{min-length      | 0       | repeatability: drop segments shorter than L image px }"
    "{identity        | false   | repeatability: the identity instead of each homography and a shift of 0 (a self-check) }"
    "{threads         | 1       | repeatability: cv::setNumThreads(T) }";

namespace {

// The mode's own flags, refused without --repeatability; and mlsd_eval's sAP-only flags, refused with it.
const char* const kOwnFlags[] = {"pairs", "seed", "limit", "min-length", "identity", "threads"};
const char* const kSapFlags[] = {"topk", "score", "length-map", "clip", "validate", "fit", "validation-angle", "nfa",
                                 "merge", "merge-angle", "merge-overlap", "refine", "aspect", "size",
                                 "predictions", "predictions-out"};

const cv::Point2d kShift(7.0, -5.0);        // the integer-shift check
const double kInf = std::numeric_limits<double>::infinity();

// A segment in image px.
struct Segment
{
    cv::Point2d p1, p2;
};

// Nearest distances of one direction (from -> to) of one or more pairs.
struct Matches
{
    size_t segments = 0;                    // valid segments of the "from" view
    size_t within3 = 0, within5 = 0;        // whose nearest d_s is <= 3, <= 5 px
    size_t orthWithin5 = 0;                 // whose nearest d_o is <= 5 px
    double sum5 = 0, orthSum5 = 0;          // of those nearest distances <= 5 px

    void add(const std::vector<Segment>& from, const std::vector<Segment>& to);
    Matches& operator+=(const Matches& o);
};

// The detector under test on a BGR image, and where its coordinates put a pixel's centre.
struct Detector
{
    std::function<std::vector<cv::Vec4f>(const cv::Mat&)> detect;
    double pixelCentre = 0;
};

struct Options
{
    std::string images, gt, model, method, preset, refineImage;
    int precision = 0, limit = 0, pairs = 1, threads = 1;
    unsigned seed = 0;
    double minLength = 0;
    bool identity = false;
};

// --key's value, a whole number in lo..hi, or exit 2.
double wholeNumber(const app::CommandLine& cl, const char* key, double lo, double hi)
{
    const double v = cl.number(key);
    if (!(v >= lo && v <= hi) || v != std::floor(v))
        die(std::string("--") + key + " must be a whole number in " + std::to_string((long long)lo) + ".." +
            std::to_string((long long)hi), 2);
    return v;
}

Options readOptions(const app::CommandLine& cl)
{
    for (const char* f : kSapFlags)
        if (cl.has(f))
            die(std::string("--") + f + " is not taken with --repeatability", 2);
    Options o;
    o.images = cl.text("images");
    o.gt = cl.text("gt");
    o.model = cl.text("model");
    o.method = cl.text("method");
    o.preset = cl.text("preset");
    o.refineImage = cl.text("refine-image");
    if (!o.refineImage.empty() && o.refineImage != "on" && o.refineImage != "off")
        die("--refine-image takes on or off, got '" + o.refineImage + "'", 2);
    o.precision = app::precisionNamed(cl.text("precision"));
    o.limit = int(wholeNumber(cl, "limit", 0, 1e9));
    o.pairs = int(wholeNumber(cl, "pairs", 1, 1000));
    o.seed = unsigned(wholeNumber(cl, "seed", 0, 4294967295.0));
    o.threads = int(wholeNumber(cl, "threads", 0, 1024));
    o.minLength = cl.number("min-length");
    o.identity = cl.has("identity");
    if (!(o.minLength >= 0) || !std::isfinite(o.minLength))
        die("--min-length must be a number >= 0", 2);
    if (o.images.empty())
        die("--repeatability needs --images", 2);
    if (o.model.empty() == o.method.empty())
        die("--repeatability takes one of --model, --method", 2);
    if (!o.method.empty() && o.method != "lsd" && o.method != "fld")
        die("--method must be lsd or fld", 2);
    if (o.preset != "default" && o.preset != "official" && o.preset != "display" && o.preset != "eval")
        die("--preset must be default, official (display) or eval", 2);
    return o;
}

// A classical detector (LSD, FLD) run on the BGR image's gray, as both read 8-bit gray.
template <typename T>
std::function<std::vector<cv::Vec4f>(const cv::Mat&)> onGray(const cv::Ptr<T>& detector)
{
    return [detector](const cv::Mat& img) {
        cv::Mat gray;
        cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
        std::vector<cv::Vec4f> l;
        detector->detect(gray, l);
        return l;
    };
}

Detector makeDetector(const Options& o)
{
    Detector d;
    if (!o.model.empty())
    {
        typedef cv::mlsd::LineSegmentDetector::Params Params;
        Params p = o.preset == "eval" ? Params::forEvaluation() : o.preset == "default" ? Params() : Params::official();
        p.precision = o.precision;
        if (!o.refineImage.empty())
            p.refineInImage = p.orientByGradient = o.refineImage == "on";
        cv::Ptr<cv::mlsd::LineSegmentDetector> mlsd = cv::mlsd::createLineSegmentDetector(o.model, p);
        d.detect = [mlsd](const cv::Mat& img) { std::vector<cv::Vec4f> l; mlsd->detect(img, l); return l; };
        d.pixelCentre = 0.5;  // the image spans [0, W] (mlsd.hpp's coordinates)
    }
    else if (o.method == "lsd")
        d.detect = onGray(cv::createLineSegmentDetector());
    else
    {
#ifdef MLSD_WITH_XIMGPROC
        d.detect = onGray(cv::ximgproc::createFastLineDetector());
#else
        die("--method fld needs OpenCV's ximgproc module, which this build lacks");
#endif
    }
    return d;
}

bool isImageName(const std::string& path)
{
    const size_t dot = path.find_last_of("./");
    std::string ext = dot == std::string::npos || path[dot] != '.' ? std::string() : path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

// The file names valid.json gives, in its order. cv::FileStorage reads JSON whose top level is an
// object, and this one is an array: it is read wrapped in {"root": ...}.
std::vector<std::string> namesInGroundTruth(const std::string& gt, const std::string& dir)
{
    cv::FileStorage fs;
    try
    {
        std::string text;
        if (FILE* f = std::fopen(gt.c_str(), "rb"))
        {
            char buf[65536];
            for (size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) text.append(buf, n);
            std::fclose(f);
        }
        else
            die("cannot open ground truth '" + gt + "'");
        fs.open("{\"root\": " + text + "\n}", cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON);
    }
    catch (const cv::Exception&)
    {
    }
    if (!fs.isOpened() || !fs["root"].isSeq())
        die("ground truth '" + gt + "' is not a JSON array");
    std::vector<std::string> paths;
    for (const cv::FileNode& e : fs["root"])
    {
        const std::string name = (std::string)e["filename"];
        if (name.empty())
            die("ground truth entry " + std::to_string(paths.size()) + " lacks a filename");
        paths.push_back(dir + "/" + name);
    }
    return paths;
}

std::vector<std::string> imagePaths(const Options& o)
{
    std::vector<std::string> paths;
    if (!o.gt.empty())
        paths = namesInGroundTruth(o.gt, o.images);
    else
    {
        std::vector<cv::String> all;
        try
        {
            cv::glob(o.images, all, false);
        }
        catch (const cv::Exception&)
        {
            die("cannot list the folder '" + o.images + "'");
        }
        for (const cv::String& p : all)
            if (isImageName(p))
                paths.push_back(p);
        std::sort(paths.begin(), paths.end());
    }
    if (paths.empty())
        die("no .jpg or .png image in '" + o.images + "'");
    if (o.limit > 0 && size_t(o.limit) < paths.size())
        paths.resize(size_t(o.limit));
    return paths;
}

// H moved from pixel-centre coordinates into a detector's, whose pixel centres lie at +c.
cv::Matx33d inDetectorCoordinates(const cv::Matx33d& H, double c)
{
    const cv::Matx33d to(1, 0, c, 0, 1, c, 0, 0, 1), from(1, 0, -c, 0, 1, -c, 0, 0, 1);
    return to * H * from;
}

std::vector<Segment> detectSegments(const Detector& d, const cv::Mat& img, double minLength)
{
    std::vector<Segment> r;
    for (const cv::Vec4f& l : d.detect(img))
    {
        Segment s{cv::Point2d(l[0], l[1]), cv::Point2d(l[2], l[3])};
        if (cv::norm(s.p2 - s.p1) >= minLength)
            r.push_back(s);
    }
    return r;
}

// The segments whose both end points lie inside their own image of @p size and, mapped by @p H
// (detector coordinates), inside the other (repeatability.hpp's valid region); mapped when
// @p mapped, as they are otherwise.
std::vector<Segment> validSegments(const std::vector<Segment>& segs, const cv::Matx33d& H, cv::Size size,
                                   double c, bool mapped)
{
    std::vector<Segment> r;
    for (const Segment& s : segs)
    {
        if (app::inCommonRegion(s.p1, s.p2, H, size, c))
            r.push_back(mapped ? Segment{mapPoint(H, s.p1), mapPoint(H, s.p2)} : s);
    }
    return r;
}

// The distance of @p p to the infinite line through @p line.
double perpendicular(const cv::Point2d& p, const Segment& line)
{
    const cv::Point2d d = line.p2 - line.p1;
    return std::abs(d.cross(p - line.p1)) / cv::norm(d);
}

// The part of @p shorter's length that its projection onto @p longer's line shares with @p longer.
double overlap(const Segment& shorter, const Segment& longer)
{
    const cv::Point2d d = longer.p2 - longer.p1;
    const double len = cv::norm(d);
    const double t1 = (shorter.p1 - longer.p1).dot(d) / len, t2 = (shorter.p2 - longer.p1).dot(d) / len;
    const double shared = std::min(len, std::max(t1, t2)) - std::max(0.0, std::min(t1, t2));
    return std::max(shared, 0.0) / cv::norm(shorter.p2 - shorter.p1);
}

// d_s (repeatability.hpp).
double structuralDistance(const Segment& a, const Segment& b)
{
    return app::structuralDistance(a.p1, a.p2, b.p1, b.p2);
}

// d_o (repeatability.hpp); infinite where it would compare segments that share too little of a
// line (below 50% overlap), or a segment that has no line.
double orthogonalDistance(const Segment& a, const Segment& b)
{
    const double la = cv::norm(a.p2 - a.p1), lb = cv::norm(b.p2 - b.p1);
    if (!(la > 0) || !(lb > 0))
        return kInf;
    if ((la < lb ? overlap(a, b) : overlap(b, a)) < 0.5)
        return kInf;
    return (perpendicular(a.p1, b) + perpendicular(a.p2, b)) / 2 + (perpendicular(b.p1, a) + perpendicular(b.p2, a)) / 2;
}

// For each segment of @p from, its nearest segment of @p to by each distance.
void Matches::add(const std::vector<Segment>& from, const std::vector<Segment>& to)
{
    for (const Segment& a : from)
    {
        double ds = kInf, dOrth = kInf;
        for (const Segment& b : to)
        {
            ds = std::min(ds, structuralDistance(a, b));
            dOrth = std::min(dOrth, orthogonalDistance(a, b));
        }
        segments++;
        within3 += ds <= 3;
        if (ds <= 5) { within5++; sum5 += ds; }
        if (dOrth <= 5) { orthWithin5++; orthSum5 += dOrth; }
    }
}

Matches& Matches::operator+=(const Matches& o)
{
    segments += o.segments;
    within3 += o.within3;
    within5 += o.within5;
    orthWithin5 += o.orthWithin5;
    sum5 += o.sum5;
    orthSum5 += o.orthSum5;
    return *this;
}

// Both directions of one pair: view 1's segments against view 2's, mapped back into view 1, where
// view 2 = view 1 under @p H (pixel-centre coordinates).
void matchPair(const std::vector<Segment>& view1, const std::vector<Segment>& view2, const cv::Matx33d& H,
               cv::Size size, double c, Matches& forward, Matches& backward)
{
    const cv::Matx33d Hd = inDetectorCoordinates(H, c), back = Hd.inv();
    const std::vector<Segment> a = validSegments(view1, Hd, size, c, false);
    const std::vector<Segment> b = validSegments(view2, back, size, c, true);
    forward.add(a, b);
    backward.add(b, a);
}

double ratio(double num, double den)
{
    return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

// Rep: the fraction of each direction's segments counted by @p within, the two averaged.
double rep(const Matches& f, const Matches& b, size_t Matches::*within)
{
    return 0.5 * (ratio(double(f.*within), double(f.segments)) + ratio(double(b.*within), double(b.segments)));
}

struct Totals
{
    Matches forward, backward, shiftForward, shiftBackward;
    size_t pairs = 0, view1Valid = 0;
};

void printTotals(const Totals& t)
{
    const Matches& f = t.forward;
    const Matches& b = t.backward;
    std::printf("repeatability: pairs %zu lines/image %.1f Rep-3 %.3f Rep-5 %.3f Loc-5-struct %.2f Loc-5-orth %.2f "
                "Rep-5-orth %.3f shift-Rep-5 %.3f shift-Rep-5-orth %.3f\n",
                t.pairs, ratio(double(t.view1Valid), double(t.pairs)), rep(f, b, &Matches::within3),
                rep(f, b, &Matches::within5), ratio(f.sum5 + b.sum5, double(f.within5 + b.within5)),
                ratio(f.orthSum5 + b.orthSum5, double(f.orthWithin5 + b.orthWithin5)),
                rep(f, b, &Matches::orthWithin5), rep(t.shiftForward, t.shiftBackward, &Matches::within5),
                rep(t.shiftForward, t.shiftBackward, &Matches::orthWithin5));
}

// The random pairs of one image and its shift, added to @p t.
void measureImage(const Detector& d, const Options& o, const cv::Mat& view1, int index, Totals& t)
{
    const cv::Size size = view1.size();
    const std::vector<Segment> segs1 = detectSegments(d, view1, o.minLength);
    for (int k = 0; k < o.pairs; k++)
    {
        const cv::Matx33d H = o.identity ? cv::Matx33d::eye() : randomHomography(size, o.seed, index, k);
        cv::Mat view2;
        cv::warpPerspective(view1, view2, H, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
        Matches f, b;
        matchPair(segs1, detectSegments(d, view2, o.minLength), H, size, d.pixelCentre, f, b);
        t.forward += f;
        t.backward += b;
        t.view1Valid += f.segments;
        t.pairs++;
    }
    const cv::Point2d s = o.identity ? cv::Point2d() : kShift;
    const cv::Matx33d S(1, 0, s.x, 0, 1, s.y, 0, 0, 1);
    cv::Mat shifted;
    cv::warpAffine(view1, shifted, cv::Mat(cv::Matx23d(1, 0, s.x, 0, 1, s.y)), size, cv::INTER_LINEAR,
                   cv::BORDER_CONSTANT, cv::Scalar());
    matchPair(segs1, detectSegments(d, shifted, o.minLength), S, size, d.pixelCentre, t.shiftForward, t.shiftBackward);
}

} // namespace

void refuseOutsideMode(const app::CommandLine& cl)
{
    for (const char* f : kOwnFlags)
        if (cl.has(f))
            die(std::string("--") + f + " is taken with --repeatability only", 2);
}

int run(const app::CommandLine& cl)
{
    const Options o = readOptions(cl);
    try
    {
        app::quietOpenCV(o.threads);
        const Detector d = makeDetector(o);
        const std::vector<std::string> paths = imagePaths(o);
        const bool tty = isatty(fileno(stderr)) != 0;
        Totals t;
        for (size_t i = 0; i < paths.size(); i++)
        {
            measureImage(d, o, app::readImageOrDie(paths[i]), int(i), t);
            if (tty)
                std::fprintf(stderr, "\rmlsd_eval: %zu/%zu images", i + 1, paths.size());
            else if ((i + 1) % 10 == 0 || i + 1 == paths.size())
                std::fprintf(stderr, "mlsd_eval: %zu/%zu images\n", i + 1, paths.size());
        }
        if (tty)
            std::fprintf(stderr, "\n");
        printTotals(t);
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}

} // namespace repeatability
