// mlsd_video: M-LSD on a video file or an image sequence, through cv::VideoCapture (videoio).
//
//   mlsd_video --model M.onnx --input VIDEO_OR_PATTERN --output VIDEO_OR_PATTERN
//              [--max-frames N] [--fps F]
//
// Input: a video file, or an image sequence as a printf pattern (frames/img_%03d.png). Output: a
// video (.avi: Motion-JPEG, written by OpenCV itself; other containers as the installed videoio
// can) or an image-sequence pattern (out_%03d.png). Prints each frame's segments and FPS, then the
// average FPS over the whole run (detection and drawing, reading and writing excluded) last.

#include <opencv2/mlsd.hpp>
#include "command_line.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

// app::CommandLine (apps/common/command_line.hpp) is cv::CommandLineParser taking --key value
// as well as --key=value, and refusing unknown flags.
static const char* keys =
    "{help h     | false | print this help }"
    "{model      |       | M-LSD ONNX model, e.g. models/mlsd_320x320_tiny.onnx }"
    "{input      |       | video file, or image sequence pattern such as frames/img_%03d.png }"
    "{output     |       | .avi (Motion-JPEG) or another container videoio can write, or a pattern out_%03d.png }"
    "{max-frames | -1    | stop after this many frames (-1: all) }"
    "{fps        | 0     | frame rate written into an output video (0: the input's, else 25) }";

static bool isPattern(const std::string& s) { return s.find('%') != std::string::npos; }

using app::die;

int main(int argc, char** argv)
{
    app::toolName() = "mlsd_video";
    const app::CommandLine cl(argc, argv, keys, "mlsd_video: M-LSD on every frame of a video or an image sequence");
    const std::string model = cl.text("model"), input = cl.text("input"), output = cl.text("output");
    const long maxFrames = long(cl.number("max-frames"));
    double fps = cl.number("fps");
    if (model.empty() || input.empty() || output.empty())
        die("--model, --input and --output are required (see --help)", 2);

    try
    {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        cv::Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(model);
        cv::VideoCapture cap(input, isPattern(input) ? cv::CAP_IMAGES : cv::CAP_ANY);
        if (!cap.isOpened())
            die("cannot open input '" + input + "' as a video or an image sequence");
        if (fps <= 0)
            fps = cap.get(cv::CAP_PROP_FPS) > 0 ? cap.get(cv::CAP_PROP_FPS) : 25.0;

        cv::VideoWriter writer;
        cv::Mat frame;
        long n = 0;
        double totalMs = 0;
        while ((maxFrames < 0 || n < maxFrames) && cap.read(frame) && !frame.empty())
        {
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<cv::Vec4f> lines;
            lsd->detect(frame, lines);
            lsd->drawSegments(frame, lines);
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            if (!writer.isOpened())
            {
                const bool seq = isPattern(output);
                const int fourcc = seq ? 0 : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
                if (!writer.open(output, seq ? cv::CAP_IMAGES : cv::CAP_ANY, fourcc, fps, frame.size(), true))
                    die("cannot open output '" + output + "' for writing");
            }
            writer.write(frame);
            totalMs += ms;
            n++;
            std::printf("frame %ld: %zu segments, %.1f ms, %.1f FPS\n", n, lines.size(), ms, 1000.0 / ms);
        }
        if (n == 0)
            die("no frame could be read from '" + input + "'");
        std::printf("frames: %ld\naverage_fps: %.2f\n", n, 1000.0 * n / totalMs);
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
