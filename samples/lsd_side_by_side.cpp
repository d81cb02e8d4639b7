// M-LSD as a drop-in for OpenCV's LSD: both detectors behind the same cv::Ptr<cv::LineSegmentDetector>,
// run on one image, drawn side by side.
//
//   lsd_side_by_side --model models/mlsd_512x512_large.onnx [--output side_by_side.png] [IMAGE]

#include <opencv2/mlsd.hpp>
#include "command_line.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>

// app::CommandLine (apps/common/command_line.hpp) is cv::CommandLineParser taking --key value
// as well as --key=value, and refusing unknown flags.
static const char* keys =
    "{help h   | false            | print this help }"
    "{model    |                  | M-LSD ONNX model, e.g. models/mlsd_512x512_large.onnx }"
    "{output   | side_by_side.png | the image with M-LSD's segments (left) and LSD's (right) }"
    "{@image   | /usr/share/doc/opencv-doc/examples/data/building.jpg | image to read }";

int main(int argc, char** argv)
{
    app::toolName() = "lsd_side_by_side";
    const app::CommandLine cl(argc, argv, keys, "M-LSD next to cv::createLineSegmentDetector() on one image");
    const std::string model = cl.text("model"), input = cl.text("@image"), output = cl.text("output");
    if (model.empty())
        app::die("--model is required (see --help)", 2);
    cv::Mat image = cv::imread(input, cv::IMREAD_COLOR);
    if (image.empty())
        app::die("cannot read image '" + input + "'");
    try
    {
        // The same interface for both: code written against cv::LineSegmentDetector takes either.
        const cv::Ptr<cv::LineSegmentDetector> detectors[2] = {cv::mlsd::createLineSegmentDetector(model),
                                                               cv::createLineSegmentDetector()};
        const char* names[2] = {"M-LSD", "LSD"};
        cv::Mat gray, panels[2];
        cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
        for (int k = 0; k < 2; k++)
        {
            // LSD reads 8-bit gray; M-LSD takes gray or BGR (it was trained on colour).
            std::vector<cv::Vec4f> lines;
            detectors[k]->detect(k == 0 ? image : gray, lines);
            panels[k] = image.clone();
            // imgproc's LSD asserts on an empty list in its own drawSegments (M-LSD's takes it).
            if (!lines.empty())
                detectors[k]->drawSegments(panels[k], lines);
            std::cout << names[k] << ": " << lines.size() << " segments" << std::endl;
        }
        cv::Mat sheet;
        cv::hconcat(panels[0], panels[1], sheet);
        if (!cv::imwrite(output, sheet))
            app::die("cannot write '" + output + "'");
    }
    catch (const cv::Exception& e)
    {
        app::die(e.err);
    }
    return 0;
}
