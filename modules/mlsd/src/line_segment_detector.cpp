// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The detector: pre-processing -> cv::dnn forward -> decoding, behind cv::LineSegmentDetector.

#include "precomp.hpp"

namespace cv {
namespace mlsd {

namespace detail {
void checkDetectorParams(const LineSegmentDetector::Params& p)
{
    checkDecodeParams(p);
    if (p.inputSize != Size() && (p.inputSize.width < 32 || p.inputSize.height < 32 || p.inputSize.width > 4096 ||
                                  p.inputSize.height > 4096 || p.inputSize.width % 32 || p.inputSize.height % 32))
        CV_Error(Error::StsOutOfRange, "mlsd: Params::inputSize must be empty (the model's) or multiples of 32 in [32, 4096], got " +
                                       std::to_string(p.inputSize.width) + "x" + std::to_string(p.inputSize.height));
}

} // namespace detail

LineSegmentDetector::Params::Params()
    : scoreThreshold(0.10f), lengthThreshold(20.f), topK(200), refineEndpoints(false),
      validateSegments(true), validationAngle(22.5f), nfaThreshold(0.f), fitToImage(true),
      mergeAngle(3.f), mergeDistance(2.f), mergeOverlap(0.5f), refineInImage(true), orientByGradient(true), clipToImage(true),
      inputSize(), keepAspectRatio(false),
      backend(dnn::DNN_BACKEND_OPENCV), target(dnn::DNN_TARGET_CPU), fastConvolution(true), fastConvolutionKernel("auto"),
      precision(PRECISION_FP32)
{
}

LineSegmentDetector::Params LineSegmentDetector::Params::official()
{
    Params p;
    p.scoreThreshold = 0.10f;
    p.lengthThreshold = 40.f;  // the official 20 output-map px
    p.validateSegments = false;
    p.fitToImage = false;
    p.mergeDistance = 0.f;
    p.refineInImage = false;
    p.orientByGradient = false;
    p.clipToImage = false;
    return p;
}

LineSegmentDetector::Params LineSegmentDetector::Params::forControlNet()
{
    Params p = official();
    p.scoreThreshold = 0.10f;
    p.lengthThreshold = 0.2f;  // the annotator's distance threshold 0.1, in output-map px
    p.topK = 200;
    p.inputSize = Size(512, 512);
    return p;
}

LineSegmentDetector::Params LineSegmentDetector::Params::forEvaluation()
{
    Params p = official();
    p.topK = 1000;
    p.scoreThreshold = 0.f;
    p.lengthThreshold = 0.f;
    return p;
}

namespace {

// A field of Params::read(), left as it is where the node lacks it; bools are stored as ints.
template <typename T>
void readField(const FileNode& fn, const char* name, T& field)
{
    if (!fn[name].empty())
        fn[name] >> field;
}

void readField(const FileNode& fn, const char* name, bool& field)
{
    int v = field;
    readField(fn, name, v);
    field = v != 0;
}

void readField(const FileNode& fn, const char* name, Size& field)
{
    std::vector<int> v;
    readField(fn, name, v);
    if (v.size() == 2)
        field = Size(v[0], v[1]);
}

} // namespace

void LineSegmentDetector::Params::read(const FileNode& fn)
{
    if (fn.empty())
        return;
    readField(fn, "scoreThreshold", scoreThreshold);
    readField(fn, "lengthThreshold", lengthThreshold);
    readField(fn, "topK", topK);
    readField(fn, "refineEndpoints", refineEndpoints);
    readField(fn, "validateSegments", validateSegments);
    readField(fn, "validationAngle", validationAngle);
    readField(fn, "nfaThreshold", nfaThreshold);
    readField(fn, "fitToImage", fitToImage);
    readField(fn, "mergeAngle", mergeAngle);
    readField(fn, "mergeDistance", mergeDistance);
    readField(fn, "mergeOverlap", mergeOverlap);
    readField(fn, "refineInImage", refineInImage);
    readField(fn, "orientByGradient", orientByGradient);
    readField(fn, "clipToImage", clipToImage);
    readField(fn, "inputSize", inputSize);
    readField(fn, "keepAspectRatio", keepAspectRatio);
    readField(fn, "backend", backend);
    readField(fn, "target", target);
    readField(fn, "fastConvolution", fastConvolution);
    readField(fn, "fastConvolutionKernel", fastConvolutionKernel);
    readField(fn, "precision", precision);
}

void LineSegmentDetector::Params::write(FileStorage& fs) const
{
    fs << "scoreThreshold" << scoreThreshold;
    fs << "lengthThreshold" << lengthThreshold;
    fs << "topK" << topK;
    fs << "refineEndpoints" << int(refineEndpoints);
    fs << "validateSegments" << int(validateSegments);
    fs << "validationAngle" << validationAngle;
    fs << "nfaThreshold" << nfaThreshold;
    fs << "fitToImage" << int(fitToImage);
    fs << "mergeAngle" << mergeAngle;
    fs << "mergeDistance" << mergeDistance;
    fs << "mergeOverlap" << mergeOverlap;
    fs << "refineInImage" << int(refineInImage);
    fs << "orientByGradient" << int(orientByGradient);
    fs << "clipToImage" << int(clipToImage);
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
        // Kept: a change of the fast convolution settings (fastConvolutionSettingsFor) re-imports the graph.
        modelBytes = detail::readModelFile(model);
        modelName = "model '" + model + "'";
        applyParams(p);
        // drawSegments/compareSegments are imgproc's own, so that they behave identically.
        imgprocDetector = cv::createLineSegmentDetector();
    }

    void detect(InputArray image, OutputArray lines, OutputArray width, OutputArray prec, OutputArray nfa) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        const bool measure = width.needed() || prec.needed() || nfa.needed();
        std::vector<detail::Segment> segments;
        const double precValue = run(image, measure, segments);
        detail::writeSegments(segments, lines, noArray(), width, prec, nfa, precValue);
    }

    void detectWithScores(InputArray image, OutputArray lines, OutputArray scores) CV_OVERRIDE
    {
        CV_TRACE_FUNCTION();
        std::vector<detail::Segment> segments;
        run(image, false, segments);
        detail::writeSegments(segments, lines, scores, noArray(), noArray(), noArray(), 0.0);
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
        imgprocDetector->drawSegments(image, segmentsOrNone(lines));
    }

    int compareSegments(const Size& size, InputArray lines1, InputArray lines2, InputOutputArray image) CV_OVERRIDE
    {
        return imgprocDetector->compareSegments(size, segmentsOrNone(lines1), segmentsOrNone(lines2), image);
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
    // No segment at all, in whatever form (a default Mat, an empty vector of any type), as the
    // empty set of segments imgproc's functions take; anything else as it is.
    static Mat segmentsOrNone(InputArray lines)
    {
        if (lines.empty())
            return Mat(0, 1, CV_32FC4);
        return lines.getMat();
    }

    void applyParams(const Params& p)
    {
        // Throws for a kernel or precision this CPU lacks, before anything changes.
        const detail::FastConvolutionSettings settings = detail::fastConvolutionSettingsFor(p);
        if (!configured || settings != fastConvolution)
        {
            net = detail::loadModelFromBuffer(modelBytes, modelName, info, settings);
            fastConvolution = settings;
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

    // The decode stages on the network's maps; the image is read (its support measured) when
    // validation is on or @p measure asks for width, prec and nfa. Returns the prec value.
    double run(InputArray image, bool measure, std::vector<detail::Segment>& segments)
    {
        std::lock_guard<std::mutex> lock(mutex);
        Size inputSize;
        Mat maps = forward(image, inputSize);
        Mat gray, image8u;
        if (measure || detail::decodeReadsImage(params))
        {
            gray = detail::validationImage(blob);
            if (params.refineInImage)
                image8u = detail::refinementImage(image);
        }
        detail::decodeStages(maps, gray.empty() ? nullptr : &gray, image8u.empty() ? nullptr : &image8u, inputSize,
                             image.size(), params, segments);
        return detail::alignmentProbability(params.validationAngle);
    }

    mutable std::mutex mutex;
    dnn::Net net;
    detail::ModelInfo info;
    Params params;
    bool configured = false;
    detail::FastConvolutionSettings fastConvolution;  // what the net's fast convolution layers run
    std::vector<uchar> modelBytes;
    std::string modelName;
    Mat blob;
    Ptr<cv::LineSegmentDetector> imgprocDetector;
};

} // namespace

Ptr<LineSegmentDetector> createLineSegmentDetector(const String& model, const LineSegmentDetector::Params& params)
{
    CV_TRACE_FUNCTION();
    return makePtr<LineSegmentDetectorImpl>(model, params);
}

}} // namespace cv::mlsd
