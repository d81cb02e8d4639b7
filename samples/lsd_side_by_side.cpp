// M-LSD as a drop-in for OpenCV's LSD: both detectors behind the same cv::Ptr<cv::LineSegmentDetector>,
// run on one image, drawn side by side.
//
//   lsd_side_by_side --model=models/mlsd_512x512_large.onnx [--output=side_by_side.png] [IMAGE]

#include <opencv2/mlsd.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>

static const char* keys =
    "{help h   |                  | print this help }"
    "{model    | <none>           | M-LSD ONNX model, e.g. models/mlsd_512x512_large.onnx }"
    "{output   | side_by_side.png | the image with M-LSD's segments (left) and LSD's (right) }"
    "{@image   | /usr/share/doc/opencv-doc/examples/data/building.jpg | image to read }";

int main(int argc, char** argv)
{
    cv::CommandLineParser parser(argc, argv, keys);
    parser.about("M-LSD next to cv::createLineSegmentDetector() on one image");
    if (parser.has("help"))
    {
        parser.printMessage();
        return 0;
    }
    const std::string model = parser.get<std::string>("model");
    const std::string input = parser.get<std::string>("@image");
    const std::string output = parser.get<std::string>("output");
    if (!parser.check())
    {
        parser.printErrors();
        return 2;
    }
    cv::Mat image = cv::imread(input, cv::IMREAD_COLOR);
    if (image.empty())
    {
        std::cerr << "cannot read image '" << input << "'" << std::endl;
        return 1;
    }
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
            detectors[k]->drawSegments(panels[k], lines);
            std::cout << names[k] << ": " << lines.size() << " segments" << std::endl;
        }
        cv::Mat sheet;
        cv::hconcat(panels[0], panels[1], sheet);
        if (!cv::imwrite(output, sheet))
        {
            std::cerr << "cannot write '" << output << "'" << std::endl;
            return 1;
        }
    }
    catch (const cv::Exception& e)
    {
        std::cerr << e.what() << std::endl;
        return 1;
    }
    return 0;
}
