// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// mlsd._mlsd: the Python binding of cv::mlsd for a system OpenCV's cv2 (README.md: "Python,
// beside Debian's cv2"). The names, arguments and results are those of cv2.mlsd in an OpenCV built with
// the module (modules/mlsd/misc/python), with numpy arrays shaped as cv2 shapes them: an image
// is H x W (gray) or H x W x C, segments (N, 1, 4) float32 as cv2.LineSegmentDetector returns
// them, per-segment values (N,) float32. Where cv2 would return None for an empty result this
// returns an empty array of the same shape, so that len() and indexing work on every result.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/mlsd.hpp>

#include <string>
#include <vector>

namespace py = pybind11;

using Detector = cv::mlsd::LineSegmentDetector;
using Params = cv::mlsd::LineSegmentDetector::Params;
using SquareParams = cv::mlsd::SquareParams;

// cv::Size as cv2 spells it: a (width, height) pair.
namespace pybind11 { namespace detail {
template <> struct type_caster<cv::Size>
{
    PYBIND11_TYPE_CASTER(cv::Size, _("Tuple[int, int]"));
    bool load(handle src, bool)
    {
        if (!src || src.is_none() || !PySequence_Check(src.ptr()) || PyUnicode_Check(src.ptr()))
            return false;
        sequence s = reinterpret_borrow<sequence>(src);
        if (s.size() != 2)
            return false;
        make_caster<int> w, h;
        if (!w.load(s[0], true) || !h.load(s[1], true))
            return false;
        value = cv::Size(cast_op<int>(w), cast_op<int>(h));
        return true;
    }
    static handle cast(const cv::Size& s, return_value_policy, handle)
    {
        return make_tuple(s.width, s.height).release();
    }
};
}} // namespace pybind11::detail

namespace {

// The class cv::Exception becomes: cv2.error when cv2 imports (code written for cv2 catches it
// unchanged), else an mlsd.error of our own. Set once at import, never freed (it must outlive
// every call, up to interpreter shutdown).
PyObject* g_error = nullptr;

void raiseCvError(const cv::Exception& e)
{
    py::object type = py::reinterpret_borrow<py::object>(g_error);
    py::object err = type(e.what());
    // The attributes cv2 sets on its own cv2.error.
    err.attr("code") = e.code;
    err.attr("err") = e.err;
    err.attr("func") = e.func;
    err.attr("file") = e.file;
    err.attr("line") = e.line;
    err.attr("msg") = e.msg;
    PyErr_SetObject(g_error, err.ptr());
}

std::string typeName(py::handle obj)
{
    return py::str(py::type::of(obj).attr("__name__")).cast<std::string>();
}

// An image argument as a cv::Mat over the array's own memory (copied first only where numpy's
// layout is not cv::Mat's: a strided or reversed view). `keep` holds the array that the Mat
// points into for as long as the call runs without the GIL.
cv::Mat imageArg(py::handle obj, py::array& keep, const char* name)
{
    if (obj.is_none())
        throw py::type_error(std::string(name) + ": expected a numpy array (H x W, or H x W x 1, 3 or 4), got None");
    if (!py::isinstance<py::array>(obj))
        throw py::type_error(std::string(name) + ": expected a numpy array (H x W, or H x W x 1, 3 or 4), got " +
                             typeName(obj));
    int depth;
    if (py::isinstance<py::array_t<uint8_t>>(obj))
        depth = CV_8U;
    else if (py::isinstance<py::array_t<uint16_t>>(obj))
        depth = CV_16U;
    else if (py::isinstance<py::array_t<float>>(obj))
        depth = CV_32F;
    else if (py::isinstance<py::array_t<double>>(obj))
        depth = CV_64F;
    else
        throw py::type_error(std::string(name) + ": expected dtype uint8 (or uint16, float32, float64 in 0..1), got " +
                             py::str(obj.attr("dtype")).cast<std::string>());
    py::array a = py::array::ensure(obj, py::array::c_style);
    if (!a)
        throw py::value_error(std::string(name) + ": cannot be copied into a contiguous array");
    int channels = 1;
    if (a.ndim() == 3)
        channels = int(a.shape(2));
    else if (a.ndim() != 2)
        throw py::value_error(std::string(name) + ": expected 2 or 3 dimensions (H x W or H x W x C), got " +
                              std::to_string(a.ndim()));
    if (channels != 1 && channels != 3 && channels != 4)
        throw py::value_error(std::string(name) + ": expected 1, 3 (BGR) or 4 (BGRA) channels, got " +
                              std::to_string(channels));
    if (a.size() == 0)
        throw py::value_error(std::string(name) + ": the image is empty (shape with a 0)");
    if (a.shape(0) > INT_MAX || a.shape(1) > INT_MAX)
        throw py::value_error(std::string(name) + ": the image is too large");
    keep = a;
    return cv::Mat(int(a.shape(0)), int(a.shape(1)), CV_MAKETYPE(depth, channels), const_cast<void*>(a.data()));
}

// Segments given by the caller: anything numpy turns into float32 values, 4 per segment
// ((N, 1, 4) as returned, or (N, 4)).
cv::Mat linesArg(py::handle obj, py::array& keep, const char* name)
{
    if (obj.is_none())
        throw py::type_error(std::string(name) + ": expected segments (N, 1, 4) or (N, 4), got None");
    using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;
    Floats a = Floats::ensure(obj);
    if (!a)
        throw py::type_error(std::string(name) + ": expected numbers, 4 per segment (N, 1, 4) or (N, 4)");
    if (a.size() == 0)
        return cv::Mat();
    if (a.ndim() == 0 || a.shape(a.ndim() - 1) != 4)
        throw py::value_error(std::string(name) + ": expected 4 values (x1, y1, x2, y2) per segment, shape (N, 1, 4) or (N, 4)");
    keep = a;
    return cv::Mat(int(a.size() / 4), 1, CV_32FC4, const_cast<float*>(a.data()));
}

py::array_t<float> linesResult(const std::vector<cv::Vec4f>& lines)
{
    py::array_t<float> r({py::ssize_t(lines.size()), py::ssize_t(1), py::ssize_t(4)});
    if (!lines.empty())
        std::memcpy(r.mutable_data(), lines.data(), lines.size() * sizeof(cv::Vec4f));
    return r;
}

// A 1 x N (or N x 1) CV_32F output as (N,).
py::array_t<float> valuesResult(const cv::Mat& m)
{
    cv::Mat f;
    if (!m.empty())
        m.convertTo(f, CV_32F);
    py::array_t<float> r(py::ssize_t(f.total()));
    if (!f.empty())
        std::memcpy(r.mutable_data(), f.ptr<float>(), f.total() * sizeof(float));
    return r;
}

// detect()'s width, prec and nfa (N x 1 CV_64F) as cv2's LSD gives them: (N, 1) float64.
py::array_t<double> lsdColumnResult(const cv::Mat& m)
{
    cv::Mat d;
    if (!m.empty())
        m.convertTo(d, CV_64F);
    py::array_t<double> r({py::ssize_t(d.total()), py::ssize_t(1)});
    if (!d.empty())
        std::memcpy(r.mutable_data(), d.ptr<double>(), d.total() * sizeof(double));
    return r;
}

py::array_t<float> valuesResult(const std::vector<float>& v)
{
    py::array_t<float> r(py::ssize_t(v.size()));
    if (!v.empty())
        std::memcpy(r.mutable_data(), v.data(), v.size() * sizeof(float));
    return r;
}

// An 8-bit image as H x W or H x W x C.
py::array imageResult(const cv::Mat& m)
{
    CV_Assert(m.depth() == CV_8U && m.dims == 2);
    std::vector<py::ssize_t> shape{m.rows, m.cols};
    if (m.channels() > 1)
        shape.push_back(m.channels());
    py::array_t<uint8_t> r(shape);
    cv::Mat dst(m.rows, m.cols, m.type(), r.mutable_data());
    m.copyTo(dst);
    return std::move(r);
}

// Squares (N, 4, 2) int32, corners (K, 2) int32.
py::array_t<int32_t> squaresResult(const std::vector<std::vector<cv::Point>>& squares)
{
    py::array_t<int32_t> r({py::ssize_t(squares.size()), py::ssize_t(4), py::ssize_t(2)});
    int32_t* p = r.mutable_data();
    for (const auto& s : squares)
    {
        CV_Assert(s.size() == 4);
        for (const cv::Point& c : s)
        {
            *p++ = c.x;
            *p++ = c.y;
        }
    }
    return r;
}

py::array_t<int32_t> pointsResult(const std::vector<cv::Point>& points)
{
    py::array_t<int32_t> r({py::ssize_t(points.size()), py::ssize_t(2)});
    if (!points.empty())
        std::memcpy(r.mutable_data(), points.data(), points.size() * sizeof(cv::Point));
    return r;
}

// What detectSquares() and decodeSquares() write, and how it is returned.
struct SquaresOutput
{
    std::vector<std::vector<cv::Point>> squares;
    std::vector<float> scores;
    std::vector<cv::Vec4f> lines;
    std::vector<cv::Point> corners;
    py::tuple result() const
    {
        return py::make_tuple(squaresResult(squares), valuesResult(scores), linesResult(lines), pointsResult(corners));
    }
};

// Output maps of the network, (1, C, h, w) float32.
cv::Mat mapsArg(py::handle obj, py::array& keep)
{
    if (obj.is_none())
        throw py::type_error("maps: expected a (1, C, h, w) float32 array, got None");
    using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;
    Floats a = Floats::ensure(obj);
    if (!a)
        throw py::type_error("maps: expected a (1, C, h, w) float32 array");
    if (a.ndim() != 4)
        throw py::value_error("maps: expected 4 dimensions (1, C, h, w), got " + std::to_string(a.ndim()));
    keep = a;
    const int sizes[] = {int(a.shape(0)), int(a.shape(1)), int(a.shape(2)), int(a.shape(3))};
    return cv::Mat(4, sizes, CV_32F, const_cast<float*>(a.data()));
}

std::string paramsRepr(const Params& p)
{
    return "LineSegmentDetector.Params(scoreThreshold=" + std::to_string(p.scoreThreshold) +
           ", lengthThreshold=" + std::to_string(p.lengthThreshold) + ", topK=" + std::to_string(p.topK) +
           ", validateSegments=" + (p.validateSegments ? "True" : "False") +
           ", mergeDistance=" + std::to_string(p.mergeDistance) + ", refineInImage=" + (p.refineInImage ? "True" : "False") +
           ", clipToImage=" + (p.clipToImage ? "True" : "False") +
           ", inputSize=(" + std::to_string(p.inputSize.width) + ", " + std::to_string(p.inputSize.height) + "), ...)";
}

} // namespace

PYBIND11_MODULE(_mlsd, m)
{
    m.doc() = "M-LSD line segment detection through the system OpenCV's cv::dnn (the cv2.mlsd API).";

    try
    {
        g_error = py::object(py::module_::import("cv2").attr("error")).release().ptr();
    }
    catch (py::error_already_set&)
    {
        // No usable cv2: our own class, so that errors still have a type to catch.
        PyErr_Clear();
        g_error = PyErr_NewExceptionWithDoc("mlsd.error", "An OpenCV error (cv2.error where cv2 is installed).",
                                            PyExc_Exception, nullptr);
    }
    m.attr("error") = py::handle(g_error);
    py::register_exception_translator([](std::exception_ptr p) {
        try
        {
            if (p)
                std::rethrow_exception(p);
        }
        catch (const cv::Exception& e)
        {
            raiseCvError(e);
        }
    });

    py::class_<Detector, std::shared_ptr<Detector>> detector(m, "LineSegmentDetector", R"doc(
M-LSD line segment detector (cv::mlsd::LineSegmentDetector), created by createLineSegmentDetector().

detect() releases the GIL. One detector serialises its own calls; give each thread its own
detector for parallel throughput (cv2.setNumThreads sets cv::dnn's threads per call).)doc");
    detector.attr("PRECISION_FP32") = int(Detector::PRECISION_FP32);
    detector.attr("PRECISION_INT16") = int(Detector::PRECISION_INT16);
    detector.attr("PRECISION_BF16") = int(Detector::PRECISION_BF16);
    detector.attr("PRECISION_INT8") = int(Detector::PRECISION_INT8);

    py::class_<Params> params(detector, "Params", R"doc(
Detection settings (cv::mlsd::LineSegmentDetector::Params): the same fields, same units and
defaults as the C++ struct (modules/mlsd/include/opencv2/mlsd.hpp documents each). Out-of-range
values are refused with mlsd.error when the detector is created or setParams() is called.)doc");
    params.def(py::init<>(), "The defaults: the drop-in decode (validation, merging, clipping on).")
        .def_readwrite("scoreThreshold", &Params::scoreThreshold, "Centre score threshold, 0..1 (default 0.10).")
        .def_readwrite("lengthThreshold", &Params::lengthThreshold,
                       "Length threshold in network-input px (default 20; the official 40).")
        .def_readwrite("topK", &Params::topK, "Centres considered, best first (default 200).")
        .def_readwrite("refineEndpoints", &Params::refineEndpoints, "Average end points with the 3x3 neighbours'.")
        .def_readwrite("validateSegments", &Params::validateSegments, "Keep only segments the image supports (a contrario).")
        .def_readwrite("validationAngle", &Params::validationAngle, "Validation angle tolerance, degrees (22.5).")
        .def_readwrite("nfaThreshold", &Params::nfaThreshold, "Validation keeps -log10(NFA) > this (0).")
        .def_readwrite("fitToImage", &Params::fitToImage, "Move segments onto the edge their pixels fit.")
        .def_readwrite("mergeAngle", &Params::mergeAngle, "Near-duplicate direction tolerance, degrees (3).")
        .def_readwrite("mergeDistance", &Params::mergeDistance, "Near-duplicate distance, input px; 0: no merging (2).")
        .def_readwrite("mergeOverlap", &Params::mergeOverlap, "Near-duplicate overlap fraction (0.5).")
        .def_readwrite("refineInImage", &Params::refineInImage, "Refine segments in the image itself, at its resolution (True).")
        .def_readwrite("orientByGradient", &Params::orientByGradient, "End points in LSD's order, by the gradient (True).")
        .def_readwrite("clipToImage", &Params::clipToImage, "Clip segments to the image rectangle.")
        .def_readwrite("inputSize", &Params::inputSize, "Network input (width, height); (0, 0): the model's own.")
        .def_readwrite("keepAspectRatio", &Params::keepAspectRatio, "Run at the image's aspect ratio.")
        .def_readwrite("backend", &Params::backend, "cv::dnn backend (cv2.dnn.DNN_BACKEND_OPENCV).")
        .def_readwrite("target", &Params::target, "cv::dnn target (cv2.dnn.DNN_TARGET_CPU).")
        .def_readwrite("fastConvolution", &Params::fastConvolution, "This module's convolution layer (default True).")
        .def_readwrite("fastConvolutionKernel", &Params::fastConvolutionKernel,
                       "'auto', 'scalar' or a kernel of getFastConvolutionKernels().")
        .def_readwrite("precision", &Params::precision, "LineSegmentDetector.PRECISION_FP32, PRECISION_INT16, PRECISION_BF16 or PRECISION_INT8.")
        .def_static("official", &Params::official, "The official M-LSD pipeline's decode, exactly.")
        .def_static("forEvaluation", &Params::forEvaluation, "official() with top-K 1000, score > 0, no length threshold.")
        .def_static("forControlNet", &Params::forControlNet,
                    "ControlNet's mlsd annotator settings (score > 0.1, length > 0.1 map px, 512x512 input).")
        .def("__repr__", &paramsRepr);

    py::class_<SquareParams>(m, "SquareParams", R"doc(
The squares mode's thresholds and weights (cv::mlsd::SquareParams; defaults: the official pred_squares').)doc")
        .def(py::init<>())
        .def_readwrite("scoreThreshold", &SquareParams::scoreThreshold)
        .def_readwrite("topK", &SquareParams::topK)
        .def_readwrite("outsideRatio", &SquareParams::outsideRatio)
        .def_readwrite("insideRatio", &SquareParams::insideRatio)
        .def_readwrite("wOverlap", &SquareParams::wOverlap)
        .def_readwrite("wDegree", &SquareParams::wDegree)
        .def_readwrite("wLength", &SquareParams::wLength)
        .def_readwrite("wArea", &SquareParams::wArea)
        .def_readwrite("wCenter", &SquareParams::wCenter)
        .def_readwrite("distinctSquares", &SquareParams::distinctSquares,
                       "List each quadrilateral once (True); official() keeps the official repeats.")
        .def_static("official", &SquareParams::official, "The official pred_squares output exactly, repeats included.");

    detector
        .def(
            "detect",
            [](Detector& self, py::handle image) {
                py::array keep;
                cv::Mat img = imageArg(image, keep, "image");
                std::vector<cv::Vec4f> lines;
                cv::Mat width, prec, nfa;
                {
                    py::gil_scoped_release nogil;
                    self.detect(img, lines, width, prec, nfa);
                }
                return py::make_tuple(linesResult(lines), lsdColumnResult(width), lsdColumnResult(prec), lsdColumnResult(nfa));
            },
            py::arg("image"), R"doc(
detect(image) -> lines, width, prec, nfa

Line segments of a BGR uint8 image (H x W x 3; also gray H x W, BGRA, or uint16 / float 0..1).
lines: (N, 1, 4) float32 (x1, y1, x2, y2) in image pixels, best first; width, prec, nfa: (N, 1)
float64 with LSD's meaning, as cv2's LSD returns them. No segment gives N = 0, not an error.)doc")
        .def(
            "detectWithScores",
            [](Detector& self, py::handle image) {
                py::array keep;
                cv::Mat img = imageArg(image, keep, "image");
                std::vector<cv::Vec4f> lines;
                std::vector<float> scores;
                {
                    py::gil_scoped_release nogil;
                    self.detectWithScores(img, lines, scores);
                }
                return py::make_tuple(linesResult(lines), valuesResult(scores));
            },
            py::arg("image"), R"doc(
detectWithScores(image) -> lines, scores

As detect(), with each segment's centre score (N,) float32 in (0, 1).)doc")
        .def(
            "detectSquares",
            [](Detector& self, py::handle image, const SquareParams& sp) {
                py::array keep;
                cv::Mat img = imageArg(image, keep, "image");
                SquaresOutput out;
                {
                    py::gil_scoped_release nogil;
                    self.detectSquares(img, out.squares, out.scores, out.lines, out.corners, sp);
                }
                return out.result();
            },
            py::arg("image"), py::arg("params") = SquareParams(), R"doc(
detectSquares(image, params=SquareParams()) -> squares, scores, lines, corners

The official squares mode. squares: (N, 4, 2) int32 corners (top-left, top-right, bottom-right,
bottom-left), best first; scores (N,) float32; lines (M, 1, 4) float32, the merged lines;
corners (K, 2) int32, every corner candidate. Image pixels throughout.)doc")
        .def(
            "drawSegments",
            [](Detector& self, py::handle image, py::handle lines) {
                py::array keepImage, keepLines;
                cv::Mat img = imageArg(image, keepImage, "image");
                cv::Mat segs = linesArg(lines, keepLines, "lines");
                // In place where the caller's own array can take it (BGR uint8, writable), as cv2 does.
                const bool inPlace = keepImage.ptr() == image.ptr() && keepImage.writeable() && img.type() == CV_8UC3;
                if (!inPlace)
                    img = img.clone();
                const uchar* before = img.data;
                self.drawSegments(img, segs);
                if (inPlace && img.data == before)
                    return py::reinterpret_borrow<py::object>(image);
                return py::object(imageResult(img));
            },
            py::arg("image"), py::arg("lines"), R"doc(
drawSegments(image, lines) -> image

Draws segments as cv2.LineSegmentDetector.drawSegments does; a writable BGR uint8 array is drawn
in place and returned, any other image is converted (gray to BGR) into a new array.)doc")
        .def(
            "compareSegments",
            [](Detector& self, const cv::Size& size, py::handle lines1, py::handle lines2) {
                py::array k1, k2;
                cv::Mat a = linesArg(lines1, k1, "lines1"), b = linesArg(lines2, k2, "lines2");
                if (size.width <= 0 || size.height <= 0)
                    throw py::value_error("size: expected a positive (width, height)");
                // Drawn onto black: LSD's compareSegments takes its size from the image it is given.
                cv::Mat image(size, CV_8UC3, cv::Scalar::all(0));
                const int n = self.compareSegments(size, a, b, image);
                return py::make_tuple(n, imageResult(image));
            },
            py::arg("size"), py::arg("lines1"), py::arg("lines2"), R"doc(
compareSegments(size, lines1, lines2) -> count, image

As cv2.LineSegmentDetector.compareSegments: the number of non-overlapping pixels and an image
of size (width, height) with lines1 in blue and lines2 in red.)doc")
        .def("getParams", &Detector::getParams, "The current settings (a copy).")
        .def("setParams", &Detector::setParams, py::arg("params"),
             "Replaces the settings; mlsd.error when a field is out of range (the old ones stay).")
        .def("getInputSize", &Detector::getInputSize, "The model's input (width, height), read from the graph.")
        .def("getModelVariant", &Detector::getModelVariant, "'tiny' or 'large', read from the graph.")
        .def("__repr__", [](Detector& self) {
            const cv::Size s = self.getInputSize();
            return "<mlsd.LineSegmentDetector " + self.getModelVariant() + " " + std::to_string(s.width) + "x" +
                   std::to_string(s.height) + ">";
        });

    m.def(
        "createLineSegmentDetector",
        [](py::object model, const Params& p) {
            if (model.is_none())
                throw py::type_error("model: expected a path (str or os.PathLike), got None");
            py::object fs = py::module_::import("os").attr("fspath")(model);
            const std::string path = py::isinstance<py::bytes>(fs) ? fs.cast<std::string>() : py::str(fs).cast<std::string>();
            cv::Ptr<Detector> d;
            {
                py::gil_scoped_release nogil;
                d = cv::mlsd::createLineSegmentDetector(path, p);
            }
            return std::shared_ptr<Detector>(d);
        },
        py::arg("model"), py::arg("params") = Params(), R"doc(
createLineSegmentDetector(model, params=LineSegmentDetector.Params()) -> LineSegmentDetector

Loads an M-LSD ONNX model (e.g. models/mlsd_512x512_large.onnx); mlsd.error when the file is
missing, not ONNX, not an M-LSD graph, or cv::dnn cannot run it.)doc");

    m.def("getFastConvolutionKernels", &cv::mlsd::getFastConvolutionKernels,
          "The fast convolution kernels this build and CPU have, best first; 'scalar' last.");

    m.def(
        "decodeSegments",
        [](py::handle maps, const cv::Size& inputSize, const cv::Size& imageSize, const Params& p, py::handle image) {
            py::array keepMaps, keepImage;
            cv::Mat blob = mapsArg(maps, keepMaps);
            cv::Mat img;
            if (!image.is_none())
                img = imageArg(image, keepImage, "image");
            std::vector<cv::Vec4f> lines;
            std::vector<float> scores;
            {
                py::gil_scoped_release nogil;
                if (img.empty())
                    cv::mlsd::decodeSegments(blob, inputSize, imageSize, p, lines, scores);
                else
                    cv::mlsd::decodeSegments(blob, inputSize, imageSize, p, lines, scores, img);
            }
            return py::make_tuple(linesResult(lines), valuesResult(scores));
        },
        py::arg("maps"), py::arg("inputSize"), py::arg("imageSize"), py::arg("params"), py::arg("image") = py::none(),
        R"doc(
decodeSegments(maps, inputSize, imageSize, params, image=None) -> lines, scores

The decode stages of detect() on the network's output maps (1, C, h, w) float32 (from another
runtime): segments (N, 1, 4) float32 in pixels of imageSize (width, height), scores (N,) float32.
Validation runs only when image (the image the maps come from) is given.)doc");

    m.def(
        "decodeSquares",
        [](py::handle maps, const cv::Size& inputSize, const cv::Size& imageSize, const SquareParams& sp) {
            py::array keep;
            cv::Mat blob = mapsArg(maps, keep);
            SquaresOutput out;
            {
                py::gil_scoped_release nogil;
                cv::mlsd::decodeSquares(blob, inputSize, imageSize, sp, out.squares, out.scores, out.lines, out.corners);
            }
            return out.result();
        },
        py::arg("maps"), py::arg("inputSize"), py::arg("imageSize"), py::arg("params") = SquareParams(),
        "decodeSquares(maps, inputSize, imageSize, params=SquareParams()) -> squares, scores, lines, corners\n\n"
        "The squares mode on output maps; results as LineSegmentDetector.detectSquares().");

    m.def(
        "drawLineMap",
        [](const cv::Size& size, py::handle lines, int thickness) {
            py::array keep;
            cv::Mat segs = linesArg(lines, keep, "lines");
            cv::Mat map;
            cv::mlsd::drawLineMap(size, segs, map, thickness);
            return imageResult(map);
        },
        py::arg("size"), py::arg("lines"), py::arg("thickness") = 1, R"doc(
drawLineMap(size, lines, thickness=1) -> map

ControlNet's conditioning image: white (255) segments on black, (height, width) uint8 for size
(width, height), end points truncated to integers and drawn 8-connected as its annotator does.)doc");

    // The body of mlsd.ControlNetAnnotator.__call__ (mlsd/__init__.py), here so that the whole
    // annotator runs without the GIL. As ControlNet's gradio_hough2image.py: the RGB image resized
    // to the detection size by its resize_image() (Lanczos when enlarging, area otherwise), the
    // network run at that size, the map drawn there and resized to the output size with nearest
    // neighbour.
    m.def(
        "_controlNetLineMap",
        [](Detector& self, py::handle image, float thrV, float thrD, int detectResolution, int imageResolution) {
            py::array keep;
            cv::Mat rgb = imageArg(image, keep, "input_image");
            cv::Mat map;
            {
                py::gil_scoped_release nogil;
                const cv::Size detectSize = cv::mlsd::controlNetInputSize(rgb.size(), detectResolution);
                const cv::Size outputSize = cv::mlsd::controlNetInputSize(rgb.size(), imageResolution);
                const bool enlarging = detectResolution > std::min(rgb.cols, rgb.rows);
                cv::Mat resized, bgr;
                cv::resize(rgb, resized, detectSize, 0, 0, enlarging ? cv::INTER_LANCZOS4 : cv::INTER_AREA);
                cv::cvtColor(resized, bgr, rgb.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_RGB2BGR);
                Params p = self.getParams();
                p.scoreThreshold = thrV;
                p.lengthThreshold = 2.f * thrD;  // the annotator's unit: output-map px, 2 input px each
                p.inputSize = detectSize;
                self.setParams(p);
                std::vector<cv::Vec4f> lines;
                self.detect(bgr, lines);
                cv::Mat drawn;
                cv::mlsd::drawLineMap(detectSize, lines, drawn);
                cv::resize(drawn, map, outputSize, 0, 0, cv::INTER_NEAREST);
            }
            return imageResult(map);
        },
        py::arg("detector"), py::arg("input_image"), py::arg("thr_v"), py::arg("thr_d"), py::arg("detect_resolution"),
        py::arg("image_resolution"));

    m.def("controlNetInputSize", &cv::mlsd::controlNetInputSize, py::arg("imageSize"), py::arg("resolution") = 512,
          "controlNetInputSize(imageSize, resolution=512) -> (width, height)\n\n"
          "ControlNet's resize rule: the short side scaled to resolution, both sides rounded to multiples of 64.");
}
