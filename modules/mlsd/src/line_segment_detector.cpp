// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The detector: pre-processing -> cv::dnn forward -> decoding, behind cv::LineSegmentDetector.

#include "precomp.hpp"

namespace cv {
namespace mlsd {

LineSegmentDetector::Params::Params()
    : scoreThreshold(0.10f), lengthThreshold(40.f), topK(200), clipToImage(true),
      mergeDistance(0.f), refineEndpoints(false), inputSize(), keepAspectRatio(false),
      backend(dnn::DNN_BACKEND_OPENCV), target(dnn::DNN_TARGET_CPU), fastConvolution(true), fastConvolutionKernel("auto"),
      precision(PRECISION_FP32)
{
}

LineSegmentDetector::Params LineSegmentDetector::Params::forControlNet()
{
    Params p;
    p.scoreThreshold = 0.10f;
    p.lengthThreshold = 0.2f;  // the annotator's distance threshold 0.1, in output-map px
    p.topK = 200;
    p.clipToImage = false;
    p.inputSize = Size(512, 512);
    return p;
}

LineSegmentDetector::Params LineSegmentDetector::Params::forEvaluation()
{
    Params p;
    p.topK = 1000;
    p.scoreThreshold = 0.f;
    p.lengthThreshold = 0.f;
    p.clipToImage = false;
    return p;
}

void LineSegmentDetector::Params::read(const FileNode& fn)
{
    if (fn.empty())
        return;
    if (!fn["scoreThreshold"].empty()) fn["scoreThreshold"] >> scoreThreshold;
    if (!fn["lengthThreshold"].empty()) fn["lengthThreshold"] >> lengthThreshold;
    if (!fn["topK"].empty()) fn["topK"] >> topK;
    if (!fn["clipToImage"].empty()) { int v = 0; fn["clipToImage"] >> v; clipToImage = v != 0; }
    if (!fn["mergeDistance"].empty()) fn["mergeDistance"] >> mergeDistance;
    if (!fn["refineEndpoints"].empty()) { int v = 0; fn["refineEndpoints"] >> v; refineEndpoints = v != 0; }
    if (!fn["inputSize"].empty()) { std::vector<int> v; fn["inputSize"] >> v; if (v.size() == 2) inputSize = Size(v[0], v[1]); }
    if (!fn["keepAspectRatio"].empty()) { int v = 0; fn["keepAspectRatio"] >> v; keepAspectRatio = v != 0; }
    if (!fn["backend"].empty()) fn["backend"] >> backend;
    if (!fn["target"].empty()) fn["target"] >> target;
    if (!fn["fastConvolution"].empty()) { int v = 0; fn["fastConvolution"] >> v; fastConvolution = v != 0; }
    if (!fn["fastConvolutionKernel"].empty()) fn["fastConvolutionKernel"] >> fastConvolutionKernel;
    if (!fn["precision"].empty()) fn["precision"] >> precision;
}

void LineSegmentDetector::Params::write(FileStorage& fs) const
{
    fs << "scoreThreshold" << scoreThreshold;
    fs << "lengthThreshold" << lengthThreshold;
    fs << "topK" << topK;
    fs << "clipToImage" << int(clipToImage);
    fs << "mergeDistance" << mergeDistance;
    fs << "refineEndpoints" << int(refineEndpoints);
    fs << "inputSize" << std::vector<int>{inputSize.width, inputSize.height};
    fs << "keepAspectRatio" << int(keepAspectRatio);
    fs << "backend" << backend;
    fs << "target" << target;
    fs << "fastConvolution" << int(fastConvolution);
    fs << "fastConvolutionKernel" << fastConvolutionKernel;
    fs << "precision" << precision;
}

namespace {

class LineSegmentDetectorImpl CV_FINAL : public LineSegmentDetector
{
public:
    LineSegmentDetectorImpl(const String& model, const Params& p)
    {
        detail::checkDetectorParams(p);
        // Kept: a change of backend, target or fast convolution kernel re-imports the graph.
        modelBytes = detail::readModelFile(model);
        modelWhat = "model '" + model + "'";
        applyParams(p);
        // drawSegments/compareSegments are imgproc's own, so that they behave identically.
        classical = cv::createLineSegmentDetector();
    }

    void detect(InputArray image, OutputArray lines, OutputArray width, OutputArray prec, OutputArray nfa) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        Mat scores;
        run(image, lines, scores);
        const int n = scores.cols;
        if (width.needed()) Mat(1, n, CV_32F, Scalar(1.0)).copyTo(width);
        if (prec.needed()) Mat(1, n, CV_32F, Scalar(0.0)).copyTo(prec);
        if (nfa.needed()) scores.copyTo(nfa);
    }

    void detectWithScores(InputArray image, OutputArray lines, OutputArray scores) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        Mat s;
        run(image, lines, s);
        if (scores.needed()) s.copyTo(scores);
    }

    void detectSquares(InputArray image, OutputArrayOfArrays squares, OutputArray scores, OutputArray lines,
                       OutputArray corners, const SquareParams& squareParams) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        std::lock_guard<std::mutex> lock(mutex);
        Size inputSize;
        Mat maps = forward(image, inputSize);
        decodeSquares(maps, inputSize, image.size(), squareParams, squares, scores, lines, corners);
    }

    void drawSegments(InputOutputArray image, InputArray lines) CV_OVERRIDE
    {
        classical->drawSegments(image, lines);
    }

    int compareSegments(const Size& size, InputArray lines1, InputArray lines2, InputOutputArray image) CV_OVERRIDE
    {
        return classical->compareSegments(size, lines1, lines2, image);
    }

    Params getParams() const CV_OVERRIDE
    {
        std::lock_guard<std::mutex> lock(mutex);
        return params;
    }

    void setParams(const Params& p) CV_OVERRIDE
    {
        detail::checkDetectorParams(p);
        std::lock_guard<std::mutex> lock(mutex);
        applyParams(p);
    }

    // info changes when setParams() re-imports the model: read under the same lock.
    Size getInputSize() const CV_OVERRIDE
    {
        std::lock_guard<std::mutex> lock(mutex);
        return info.inputSize;
    }
    String getModelVariant() const CV_OVERRIDE
    {
        std::lock_guard<std::mutex> lock(mutex);
        return info.variant;
    }

    // cv::Algorithm persistence: save() / write() store the Params under getDefaultName(), a valid
    // FileStorage key (Feature2D's dotted names are not), and read() applies them. The model file
    // is not part of it: it is what the detector was created with.
    String getDefaultName() const CV_OVERRIDE { return "mlsd_LineSegmentDetector"; }
    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        getParams().write(fs);
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        Params p = getParams();
        p.read(fn);
        setParams(p);
    }

private:
    void applyParams(const Params& p)
    {
        // Throws for a kernel this CPU lacks, before anything changes.
        const std::string kernel = detail::fastConvolutionKernelFor(p);
        detail::checkPrecision(p, kernel);
        if (!configured || kernel != routed || p.precision != routedPrecision)
        {
            net = detail::loadModelFromBuffer(modelBytes, modelWhat, info, kernel, p.precision);
            routed = kernel;
            routedPrecision = p.precision;
            configured = false;
        }
        if (p.backend != params.backend || !configured)
            net.setPreferableBackend(p.backend);
        if (p.target != params.target || !configured)
            net.setPreferableTarget(p.target);
        params = p;
        configured = true;
    }

    // The network's output maps for @p image; the caller holds the lock (cv::dnn::Net::forward
    // is not reentrant: one call at a time per detector).
    Mat forward(InputArray image, Size& inputSize)
    {
        inputSize = detail::networkInputSize(info.inputSize, params, image.size());
        detail::makeInputBlob(image, inputSize, info.inputChannels, blob);
        net.setInput(blob);
        return net.forward(info.outputName);
    }

    void run(InputArray image, OutputArray lines, Mat& scores)
    {
        std::lock_guard<std::mutex> lock(mutex);
        Size inputSize;
        Mat maps = forward(image, inputSize);
        decodeSegments(maps, inputSize, image.size(), params, lines, scores);
    }

    mutable std::mutex mutex;
    dnn::Net net;
    detail::ModelInfo info;
    Params params;
    bool configured = false;
    std::string routed;  // the fast convolution kernel the net runs, "" for cv::dnn's layers
    int routedPrecision = PRECISION_FP32;
    std::vector<uchar> modelBytes;
    std::string modelWhat;
    Mat blob;
    Ptr<cv::LineSegmentDetector> classical;
};

} // namespace

Ptr<LineSegmentDetector> createLineSegmentDetector(const String& model, const LineSegmentDetector::Params& params)
{
    CV_TRACE_FUNCTION();
    return makePtr<LineSegmentDetectorImpl>(model, params);
}

}} // namespace cv::mlsd
