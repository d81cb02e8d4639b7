// Uses the installed module through cv::Ptr<cv::LineSegmentDetector>, as a user would.
#include <opencv2/mlsd.hpp>
#include <cstdio>

int main(int argc, char** argv)
{
    if (argc < 2) return 2;
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar::all(30));
    cv::rectangle(img, cv::Rect(60, 40, 200, 160), cv::Scalar::all(230), cv::FILLED);
    cv::Ptr<cv::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(argv[1]);
    std::vector<cv::Vec4f> lines;
    lsd->detect(img, lines);
    std::printf("downstream: %zu segments\n", lines.size());
    return lines.empty() ? 1 : 0;
}
