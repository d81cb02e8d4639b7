// sample_check: small checks the samples' smoke tests need without any other tool.
//   sample_check size FILE                     prints WIDTH HEIGHT
//   sample_check image FILE WIDTH HEIGHT       FILE decodes, and is WIDTH x HEIGHT (-1: any)
//   sample_check decode FILE...                every FILE decodes; prints how many
//   sample_check video FILE WIDTH HEIGHT N     FILE opens with cv::VideoCapture and yields N frames of that size
//   sample_check sequence OUTDIR W H IMG...    writes IMGs resized to W x H as OUTDIR/seq_00.png, seq_01.png, ...
//   sample_check linemap FILE WIDTH HEIGHT     FILE is an 8-bit single-channel WIDTH x HEIGHT map of 0 and 255
//                                              only, with lines on it; prints the number of 255 pixels
// Exit 0 when the check holds; 1 and a one-line reason otherwise.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#ifdef MLSD_WITH_VIDEOIO
#include <opencv2/videoio.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <string>

static int fail(const std::string& msg)
{
    std::fprintf(stderr, "sample_check: %s\n", msg.c_str());
    return 1;
}

int main(int argc, char** argv)
{
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "size" && argc == 3)
    {
        cv::Mat m = cv::imread(argv[2], cv::IMREAD_UNCHANGED);
        if (m.empty()) return fail(std::string("cannot decode ") + argv[2]);
        std::printf("%d %d\n", m.cols, m.rows);
        return 0;
    }
    if (cmd == "image" && argc == 5)
    {
        cv::Mat m = cv::imread(argv[2], cv::IMREAD_UNCHANGED);
        if (m.empty()) return fail(std::string("cannot decode ") + argv[2]);
        const int w = std::atoi(argv[3]), h = std::atoi(argv[4]);
        if ((w >= 0 && m.cols != w) || (h >= 0 && m.rows != h))
            return fail(std::string(argv[2]) + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows));
        return 0;
    }
    if (cmd == "decode" && argc >= 3)
    {
        for (int i = 2; i < argc; i++)
            if (cv::imread(argv[i], cv::IMREAD_UNCHANGED).empty())
                return fail(std::string("cannot decode ") + argv[i]);
        std::printf("%d\n", argc - 2);
        return 0;
    }
    if (cmd == "linemap" && argc == 5)
    {
        cv::Mat m = cv::imread(argv[2], cv::IMREAD_UNCHANGED);
        if (m.empty()) return fail(std::string("cannot decode ") + argv[2]);
        if (m.type() != CV_8UC1) return fail(std::string(argv[2]) + " is not 8-bit single-channel");
        if (m.cols != std::atoi(argv[3]) || m.rows != std::atoi(argv[4]))
            return fail(std::string(argv[2]) + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows));
        const int on = cv::countNonZero(m == 255), off = cv::countNonZero(m == 0);
        if (on + off != int(m.total())) return fail(std::string(argv[2]) + " holds values other than 0 and 255");
        if (on < 100) return fail(std::string(argv[2]) + " has only " + std::to_string(on) + " line pixels");
        std::printf("%d\n", on);
        return 0;
    }
#ifdef MLSD_WITH_VIDEOIO
    if (cmd == "video" && argc == 6)
    {
        cv::VideoCapture cap(argv[2]);
        if (!cap.isOpened()) return fail(std::string("cannot open ") + argv[2]);
        cv::Mat f;
        int n = 0;
        while (cap.read(f) && !f.empty())
        {
            if (f.cols != std::atoi(argv[3]) || f.rows != std::atoi(argv[4]))
                return fail("frame of size " + std::to_string(f.cols) + "x" + std::to_string(f.rows));
            n++;
        }
        if (n != std::atoi(argv[5])) return fail(std::to_string(n) + " frames read");
        return 0;
    }
#endif
    if (cmd == "sequence" && argc >= 6)
    {
        const cv::Size size(std::atoi(argv[3]), std::atoi(argv[4]));
        for (int i = 5; i < argc; i++)
        {
            cv::Mat m = cv::imread(argv[i], cv::IMREAD_COLOR), r;
            if (m.empty()) return fail(std::string("cannot read ") + argv[i]);
            cv::resize(m, r, size, 0, 0, cv::INTER_AREA);
            char name[32];
            std::snprintf(name, sizeof(name), "/seq_%02d.png", i - 5);
            if (!cv::imwrite(std::string(argv[2]) + name, r)) return fail("cannot write the sequence");
        }
        return 0;
    }
    if (cmd == "photo" && argc == 6)  // a photograph-sized JPEG made from IMG
    {
        cv::Mat m = cv::imread(argv[5], cv::IMREAD_COLOR), r;
        if (m.empty()) return fail(std::string("cannot read ") + argv[5]);
        cv::resize(m, r, cv::Size(std::atoi(argv[3]), std::atoi(argv[4])), 0, 0, cv::INTER_CUBIC);
        if (!cv::imwrite(argv[2], r, {cv::IMWRITE_JPEG_QUALITY, 95})) return fail("cannot write the photo");
        return 0;
    }
    return fail("usage: sample_check image FILE W H | decode FILE... | video FILE W H N | sequence OUTDIR W H IMG... | "
                "photo OUT.jpg W H IMG");
}
