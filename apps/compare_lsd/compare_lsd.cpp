// compare_lsd: M-LSD models next to classical LSD (and FLD when OpenCV has ximgproc).
//
//   compare_lsd --models M1.onnx[,M2.onnx...] --input IMG_OR_DIR --output DIR [--runs N]
//               [--panel-height H] [--ext png|jpg] [--official] [--no-times]
//
// For every image (one at a time, so a folder of hundreds is fine) it runs each method N times
// (each once untimed before the first image), writes DIR/<image>_compare.png (a labelled panel
// per method: name, segments, median ms unless --no-times) and, at the end, DIR/summary.md (per method: mean
// segments per image, median ms, mean segments longer than 10% of the image diagonal). Progress
// on stderr.

#include <opencv2/mlsd.hpp>
#include "app_utils.hpp"

#include <opencv2/core/utils/filesystem.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#ifdef MLSD_WITH_XIMGPROC
#include <opencv2/ximgproc/fast_line_detector.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

using app::die;

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value").
const char* kKeys =
    "{help h       | false | print this help }"
    "{models       |       | comma-separated M-LSD ONNX models; required }"
    "{input        |       | an image, or a folder of images (jpg, jpeg, png, bmp, tif, tiff); required }"
    "{output       |       | folder for <image>_compare.png and summary.md (created if missing); required }"
    "{runs         | 3     | time each method N times per image (after one untimed run), report the median }"
    "{panel-height | 360   | height of each method's panel }"
    "{ext          | png   | format of the comparison images: png or jpg }"
    "{official     | false | also each model with Params::official() (the official pipeline's output), before its default }"
    "{no-times     | false | labels without times (for pictures taken while the machine is not quiet: summary.md still has them) }";

const char* kAbout = "compare_lsd: M-LSD models next to LSD (and FLD) on an image or a folder. Flags take --key value or --key=value.";

int kPanelHeight = 360;  // each method's panel, the image scaled to this height (--panel-height)

struct Method
{
    typedef std::function<void(const cv::Mat& bgr, const cv::Mat& gray, std::vector<cv::Vec4f>& lines)> Detect;
    Method(const std::string& n, const Detect& d) : name(n), detect(d) {}
    std::string name;
    Detect detect;
    std::vector<double> ms;      // every timed run, all images
    double segments = 0, longSegments = 0;
    int refused = 0;             // images it could not take
};

double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<std::string> split(const std::string& s, char sep)
{
    std::vector<std::string> r;
    size_t start = 0;
    while (start <= s.size())
    {
        size_t end = s.find(sep, start);
        if (end == std::string::npos) end = s.size();
        if (end > start) r.push_back(s.substr(start, end - start));
        start = end + 1;
    }
    return r;
}

std::vector<std::string> listImages(const std::string& input)
{
    if (!cv::utils::fs::exists(input))
        die("input '" + input + "' does not exist");
    if (!cv::utils::fs::isDirectory(input))
        return {input};
    std::vector<std::string> all, images;
    cv::utils::fs::glob(input, "*", all, false, false);
    for (const std::string& f : all)
    {
        std::string ext = f.substr(f.find_last_of('.') + 1);
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == "jpg" || ext == "jpeg" || ext == "png" || ext == "bmp" || ext == "tif" || ext == "tiff")
            images.push_back(f);
    }
    std::sort(images.begin(), images.end());
    if (images.empty())
        die("no image files in '" + input + "'");
    return images;
}

std::string baseName(const std::string& path)
{
    const size_t slash = path.find_last_of('/');
    std::string b = slash == std::string::npos ? path : path.substr(slash + 1);
    const size_t dot = b.find_last_of('.');
    return dot == std::string::npos ? b : b.substr(0, dot);
}

// The image at panel height with the segments drawn, under a label bar.
cv::Mat panel(const cv::Mat& bgr, const std::vector<cv::Vec4f>& lines, const std::string& label)
{
    const double s = double(kPanelHeight) / bgr.rows;
    cv::Mat body;
    cv::resize(bgr, body, cv::Size(std::max(1, int(std::lround(bgr.cols * s))), kPanelHeight), 0, 0, cv::INTER_AREA);
    for (const cv::Vec4f& l : lines)
        cv::line(body, cv::Point2f(l[0] * float(s), l[1] * float(s)), cv::Point2f(l[2] * float(s), l[3] * float(s)),
                 cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    cv::Mat out(kPanelHeight + 30, std::max(body.cols, 260), CV_8UC3, cv::Scalar(255, 255, 255));
    body.copyTo(out(cv::Rect(0, 30, body.cols, body.rows)));
    // The label shrinks to the panel's width rather than run into the next panel.
    double scale = 0.5;
    int baseline = 0;
    const int width = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
    if (width > out.cols - 12)
        scale *= double(out.cols - 12) / width;
    cv::putText(out, label, cv::Point(6, 21), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "compare_lsd";
    const app::CommandLine cl(argc, argv, kKeys, kAbout);
    const std::string models = cl.text("models"), input = cl.text("input"), output = cl.text("output"), ext = cl.text("ext");
    const int runs = int(cl.number("runs"));
    const bool official = cl.has("official"), times = !cl.has("no-times");
    kPanelHeight = int(cl.number("panel-height"));
    if (models.empty() || input.empty() || output.empty())
        die("--models, --input and --output are required (see --help)", 2);
    if (runs < 1)
        die("--runs must be >= 1", 2);
    if (kPanelHeight < 32 || kPanelHeight > 4096)
        die("--panel-height must be in [32, 4096]", 2);
    if (ext != "png" && ext != "jpg")
        die("--ext must be png or jpg", 2);

    try
    {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        const std::vector<std::string> images = listImages(input);
        if (!cv::utils::fs::createDirectories(output))
            die("cannot create output folder '" + output + "'");

        std::vector<Method> methods;
        for (const std::string& m : split(models, ','))
        {
            cv::Ptr<cv::mlsd::LineSegmentDetector> d = cv::mlsd::createLineSegmentDetector(m);
            const std::string name = "M-LSD " + d->getModelVariant() + " " + std::to_string(d->getInputSize().width);
            if (official)
            {
                cv::Ptr<cv::mlsd::LineSegmentDetector> o =
                    cv::mlsd::createLineSegmentDetector(m, cv::mlsd::LineSegmentDetector::Params::official());
                methods.push_back(Method(name + " official",
                                   [o](const cv::Mat& bgr, const cv::Mat&, std::vector<cv::Vec4f>& l) { o->detect(bgr, l); }));
            }
            methods.push_back(Method(name, [d](const cv::Mat& bgr, const cv::Mat&, std::vector<cv::Vec4f>& l) { d->detect(bgr, l); }));
        }
        if (methods.empty())
            die("--models names no model");
        cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector();
        methods.push_back(Method("LSD", [lsd](const cv::Mat&, const cv::Mat& gray, std::vector<cv::Vec4f>& l) { lsd->detect(gray, l); }));
#ifdef MLSD_WITH_XIMGPROC
        cv::Ptr<cv::ximgproc::FastLineDetector> fld = cv::ximgproc::createFastLineDetector();
        methods.push_back(Method("FLD", [fld](const cv::Mat&, const cv::Mat& gray, std::vector<cv::Vec4f>& l) { fld->detect(gray, l); }));
#endif

        for (size_t i = 0; i < images.size(); i++)
        {
            cv::Mat bgr = cv::imread(images[i], cv::IMREAD_COLOR), gray;
            if (bgr.empty())
                die("cannot read image '" + images[i] + "'");
            cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
            if (i == 0)
            {
                // One untimed run of each method first: a network's first forward pass also sets
                // up its layers and buffers (several times a warm run), which is not what a
                // detector that is kept and reused costs per image.
                std::vector<cv::Vec4f> warm;
                for (Method& m : methods)
                    m.detect(bgr, gray, warm);
            }
            const double longLen = 0.1 * std::hypot(bgr.cols, bgr.rows);
            std::vector<cv::Mat> panels;
            for (Method& m : methods)
            {
                std::vector<cv::Vec4f> lines;
                std::vector<double> ms;
                try
                {
                    for (int r = 0; r < runs; r++)
                    {
                        const auto t0 = std::chrono::steady_clock::now();
                        m.detect(bgr, gray, lines);
                        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                    }
                }
                catch (const cv::Exception& e)
                {
                    // A classical detector that cannot take an image (FLD on a 1x1 one) is one
                    // panel's failure, said on it and on stderr, not the end of the comparison.
                    std::fprintf(stderr, "compare_lsd: %s refused %s: %s\n", m.name.c_str(), images[i].c_str(), e.err.c_str());
                    m.refused++;
                    panels.push_back(panel(bgr, {}, m.name + ": refused this image"));
                    continue;
                }
                m.ms.insert(m.ms.end(), ms.begin(), ms.end());
                m.segments += double(lines.size());
                for (const cv::Vec4f& l : lines)
                    m.longSegments += std::hypot(l[2] - l[0], l[3] - l[1]) > longLen ? 1 : 0;
                char label[160];
                if (times)
                    std::snprintf(label, sizeof(label), "%s: %zu segments, %.1f ms", m.name.c_str(), lines.size(), median(ms));
                else
                    std::snprintf(label, sizeof(label), "%s: %zu segments", m.name.c_str(), lines.size());
                panels.push_back(panel(bgr, lines, label));
            }
            int width = 0;
            for (const cv::Mat& p : panels) width += p.cols;
            cv::Mat sheet(panels[0].rows, width, CV_8UC3);
            for (int x = 0, k = 0; k < int(panels.size()); x += panels[k].cols, k++)
                panels[k].copyTo(sheet(cv::Rect(x, 0, panels[k].cols, panels[k].rows)));
            const std::string out = output + "/" + baseName(images[i]) + "_compare." + ext;
            if (!cv::imwrite(out, sheet, {cv::IMWRITE_JPEG_QUALITY, 90}))
                die("cannot write '" + out + "'");
            std::fprintf(stderr, "compare_lsd: %zu/%zu %s\n", i + 1, images.size(), images[i].c_str());
        }

        const std::string summary = output + "/summary.md";
        std::ofstream md(summary);
        if (!md)
            die("cannot write '" + summary + "'");
        const double n = double(images.size());
        md << "Input: `" << input << "` (" << images.size() << " image" << (images.size() > 1 ? "s" : "") << "), "
           << runs << " run" << (runs > 1 ? "s" : "") << " per image, " << cv::getNumThreads() << " threads.\n\n";
        md << "| method | lines | median ms | lines longer than 10% of the diagonal |\n|---|---|---|---|\n";
        char row[256];
        for (const Method& m : methods)
        {
            std::snprintf(row, sizeof(row), "| %s | %.1f | %.1f | %.1f |\n", m.name.c_str(), m.segments / n, median(m.ms), m.longSegments / n);
            md << row;
        }
        for (const Method& m : methods)
            if (m.refused)
                md << "\n" << m.name << " refused " << m.refused << " image" << (m.refused > 1 ? "s" : "")
                   << " (counted with no segment).\n";
        if (!md)
            die("writing '" + summary + "' failed");
        std::cout << "compare_lsd: wrote " << images.size() << " comparison image(s) and " << summary << std::endl;
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
