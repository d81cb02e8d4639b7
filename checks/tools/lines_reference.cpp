// lines_reference: the C++ side of the Python binding's parity test (python/tests/test_parity.py).
//   lines_reference MODEL IMAGE [default|official|controlnet]
// prints one line per segment, "x1 y1 x2 y2 score" in C's %a (hexadecimal, every bit of the float),
// best first, from detectWithScores() with that preset (controlnet: at controlNetInputSize, as
// mlsd_detect --preset controlnet --aspect). Exit 1 and a one-line reason on error.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/mlsd.hpp>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
    if (argc < 3 || argc > 4)
    {
        std::fprintf(stderr, "usage: lines_reference MODEL IMAGE [default|official|controlnet]\n");
        return 1;
    }
    const std::string preset = argc == 4 ? argv[3] : "default";
    try
    {
        const cv::Mat image = cv::imread(argv[2], cv::IMREAD_COLOR);
        if (image.empty())
        {
            std::fprintf(stderr, "lines_reference: cannot read %s\n", argv[2]);
            return 1;
        }
        using Params = cv::mlsd::LineSegmentDetector::Params;
        Params p;
        if (preset == "official")
            p = Params::official();
        else if (preset == "controlnet")
        {
            p = Params::forControlNet();
            p.inputSize = cv::mlsd::controlNetInputSize(image.size());
        }
        else if (preset != "default")
        {
            std::fprintf(stderr, "lines_reference: unknown preset %s\n", preset.c_str());
            return 1;
        }
        std::vector<cv::Vec4f> lines;
        std::vector<float> scores;
        cv::mlsd::createLineSegmentDetector(argv[1], p)->detectWithScores(image, lines, scores);
        for (size_t k = 0; k < lines.size(); k++)
            std::printf("%a %a %a %a %a\n", lines[k][0], lines[k][1], lines[k][2], lines[k][3], scores[k]);
    }
    catch (const cv::Exception& e)
    {
        std::fprintf(stderr, "lines_reference: %s\n", e.err.c_str());
        return 1;
    }
    return 0;
}
