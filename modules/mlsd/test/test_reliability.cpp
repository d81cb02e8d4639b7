// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Reliability: hostile images and model files, concurrency, determinism, memory over time.
// Each hostile input must give valid segments or a cv::Exception that says what is wrong.

#include "test_precomp.hpp"
#include "../src/mlsd_stages.hpp"
#include "test_onnx_builder.hpp"


#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <thread>

namespace opencv_test { namespace {

typedef cv::mlsd::LineSegmentDetector::Params Params;

Ptr<cv::mlsd::LineSegmentDetector> tinyDetector(const Params& p = Params())
{
    return cv::mlsd::createLineSegmentDetector(findModel("mlsd_320x320_tiny.onnx"), p);
}

// The precisions this build and CPU run: FP32, INT16 and INT8 where there is AVX-512 VNNI, BF16
// where there is AMX-BF16.
std::vector<int> precisions()
{
    std::vector<int> p{cv::mlsd::LineSegmentDetector::PRECISION_FP32};
    if (cv::mlsd::detail::int16Available())
        p.push_back(cv::mlsd::LineSegmentDetector::PRECISION_INT16);
    if (cv::mlsd::detail::bf16Available())
        p.push_back(cv::mlsd::LineSegmentDetector::PRECISION_BF16);
    if (cv::mlsd::detail::int8Available())
        p.push_back(cv::mlsd::LineSegmentDetector::PRECISION_INT8);
    return p;
}

Params withPrecision(int precision)
{
    Params p;
    p.precision = precision;
    return p;
}

void expectValidLines(const std::vector<Vec4f>& lines, Size size, const std::string& what)
{
    for (const Vec4f& s : lines)
        for (int k = 0; k < 4; k++)
        {
            ASSERT_TRUE(std::isfinite(s[k])) << what;
            ASSERT_GE(s[k], 0.f) << what;
            ASSERT_LE(s[k], float(k % 2 ? size.height : size.width)) << what;
        }
}

// Loads @p bytes as a model file: true when it loaded, false on a cv::Exception from mlsd
// (any other exception, or a crash, fails the test).
bool loadsOrExplains(const std::string& bytes, std::string* message = nullptr)
{
    const std::string path = tempFile(".onnx");
    std::ofstream(path, std::ios::binary) << bytes;
    bool ok = false;
    try
    {
        cv::mlsd::createLineSegmentDetector(path);
        ok = true;
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("mlsd:"), std::string::npos) << e.err;
        if (message) *message = e.err;
    }
    std::remove(path.c_str());
    return ok;
}

using onnx_builder::serialize;

onnx::ModelProto officialTiny()
{
    onnx::ModelProto m;
    EXPECT_TRUE(m.ParseFromString(readBytes(findModel("mlsd_320x320_tiny.onnx"))));
    return m;
}

TEST(Mlsd_HostileImage, tiny_and_huge_images_give_valid_lines)
{
  for (int precision : precisions())
  {
    SCOPED_TRACE("precision " + std::to_string(precision));
    Ptr<cv::mlsd::LineSegmentDetector> lsd = tinyDetector(withPrecision(precision));
    RNG rng(12345);
    for (Size sz : {Size(1, 1), Size(2, 3), Size(3, 2), Size(1, 700)})
    {
        Mat img(sz, CV_8UC3);
        rng.fill(img, RNG::UNIFORM, 0, 256);
        std::vector<Vec4f> lines;
        ASSERT_NO_THROW(lsd->detect(img, lines)) << sz;
        expectValidLines(lines, sz, "small image");
    }
    // 10000x10000 8-bit: building.jpg blown up (the network sees it at 320 x 320 anyway).
    Mat gray = imread(findDataFile("images/building.jpg"), IMREAD_GRAYSCALE), huge;
    resize(gray, huge, Size(10000, 10000), 0, 0, INTER_NEAREST);
    std::vector<Vec4f> lines;
    ASSERT_NO_THROW(lsd->detect(huge, lines));
    expectValidLines(lines, huge.size(), "10000x10000");
    EXPECT_GE(lines.size(), 5u);  // ten long bars on black
  }
}

TEST(Mlsd_HostileImage, flat_and_noise_images_give_valid_lines)
{
  for (int precision : precisions())
  {
    SCOPED_TRACE("precision " + std::to_string(precision));
    Ptr<cv::mlsd::LineSegmentDetector> lsd = tinyDetector(withPrecision(precision));
    Mat black(480, 640, CV_8UC3, Scalar::all(0)), white(480, 640, CV_8UC3, Scalar::all(255)), noise(480, 640, CV_8UC3);
    RNG rng(7);
    rng.fill(noise, RNG::UNIFORM, 0, 256);
    for (const Mat& img : {black, white, noise})
    {
        std::vector<Vec4f> lines;
        std::vector<float> scores;
        ASSERT_NO_THROW(lsd->detectWithScores(img, lines, scores));
        expectValidLines(lines, img.size(), "flat/noise");
        for (float s : scores) { EXPECT_GT(s, 0.1f); EXPECT_LE(s, 1.f); }
    }
  }
}

TEST(Mlsd_HostileImage, other_depths_match_their_8bit_equivalent)
{
    Ptr<cv::mlsd::LineSegmentDetector> lsd = tinyDetector();
    Mat img = imread(findDataFile("images/home.jpg"), IMREAD_COLOR), u16, f32, f64;
    img.convertTo(u16, CV_16U, 257.0);        // 0..65535
    img.convertTo(f32, CV_32F, 1.0 / 255.0);  // 0..1
    img.convertTo(f64, CV_64F, 1.0 / 255.0);
    std::vector<Vec4f> ref, a, b, c;
    lsd->detect(img, ref);
    lsd->detect(u16, a);
    lsd->detect(f32, b);
    lsd->detect(f64, c);
    ASSERT_FALSE(ref.empty());
    EXPECT_EQ(a, ref);
    EXPECT_EQ(b, ref);
    EXPECT_EQ(c, ref);

    f32.at<Vec3f>(10, 10)[1] = std::numeric_limits<float>::quiet_NaN();
    try { lsd->detect(f32, a); ADD_FAILURE() << "NaN accepted"; }
    catch (const cv::Exception& e) { EXPECT_NE(e.err.find("NaN"), std::string::npos) << e.err; }
    Mat twoChannel(64, 64, CV_8UC2, Scalar::all(3));
    EXPECT_THROW(lsd->detect(twoChannel, a), cv::Exception);
    const int sz[] = {4, 4, 4};
    EXPECT_THROW(lsd->detect(Mat(3, sz, CV_8UC1, Scalar(0)), a), cv::Exception);
}

TEST(Mlsd_HostileModel, truncated_at_many_offsets)
{
    const std::string bytes = readBytes(findModel("mlsd_320x320_tiny.onnx"));
    std::vector<size_t> cuts = {1, 2, 5, 17, 64, 100, 1000, 4096};
    for (int i = 1; i < 40; i++)
        cuts.push_back(bytes.size() * i / 40);
    cuts.push_back(bytes.size() - 1);
    for (size_t cut : cuts)
    {
        std::string msg;
        EXPECT_FALSE(loadsOrExplains(bytes.substr(0, cut), &msg)) << "truncated at " << cut << " loaded";
    }
}

TEST(Mlsd_HostileModel, random_bytes)
{
    RNG rng(2024);
    for (int i = 0; i < 30; i++)
    {
        std::string bytes(size_t(rng.uniform(1, 20000)), '\0');
        for (char& c : bytes) c = char(rng.uniform(0, 256));
        EXPECT_FALSE(loadsOrExplains(bytes)) << "random file " << i << " loaded";
    }
}

TEST(Mlsd_HostileModel, tensor_declaring_a_huge_size)
{
    onnx::ModelProto m = officialTiny();
    for (auto& t : *m.mutable_graph()->mutable_initializer())
        if (t.dims_size() == 4)
        {
            t.set_dims(0, 1 << 20);
            t.set_dims(1, 1 << 20);
            break;
        }
    std::string msg;
    EXPECT_FALSE(loadsOrExplains(serialize(m), &msg));
    EXPECT_NE(msg.find("declares"), std::string::npos) << msg;

    onnx::ModelProto n = officialTiny();
    n.mutable_graph()->mutable_initializer(0)->set_dims(0, int64_t(1) << 62);
    EXPECT_FALSE(loadsOrExplains(serialize(n), &msg));
    EXPECT_NE(msg.find("huge"), std::string::npos) << msg;
}

// Regression (its input is kept in fuzz/corpus/model_loader): a Conv whose
// kernel_shape differs from its weight passed the loader and cv::dnn's shape inference, and
// asserted in the convolution's finalize() at the first forward pass.
TEST(Mlsd_HostileModel, conv_attributes_that_contradict_the_weight)
{
    std::string msg;
    onnx::ModelProto k = officialTiny();
    for (auto& n : *k.mutable_graph()->mutable_node())
        if (n.op_type() == "Conv")
        {
            onnx::AttributeProto* a = n.add_attribute();  // the importer reads the last one
            a->set_name("kernel_shape");
            a->set_type(onnx::AttributeProto::INTS);
            a->add_ints(5);
            a->add_ints(5);
            for (int i = n.attribute_size() - 2; i >= 0; i--)
                if (n.attribute(i).name() == "kernel_shape")
                    n.mutable_attribute()->DeleteSubrange(i, 1);
            break;
        }
    EXPECT_FALSE(loadsOrExplains(serialize(k), &msg));
    EXPECT_NE(msg.find("kernel_shape"), std::string::npos) << msg;

    onnx::ModelProto g = officialTiny();
    for (auto& n : *g.mutable_graph()->mutable_node())
        if (n.op_type() == "Conv")
        {
            onnx_builder::addInt(&n, "group", 7);
            break;
        }
    EXPECT_FALSE(loadsOrExplains(serialize(g), &msg));
    EXPECT_NE(msg.find("group"), std::string::npos) << msg;
}

// Regression (its input is kept in fuzz/corpus/model_loader): a node without
// inputs on the way to an output was read as if it had one.
TEST(Mlsd_HostileModel, nodes_without_inputs_or_outputs)
{
    std::string msg;
    onnx::ModelProto m = officialTiny();
    for (auto& n : *m.mutable_graph()->mutable_node())
        if (n.op_type() == "Transpose")
        {
            n.clear_input();
            break;
        }
    EXPECT_FALSE(loadsOrExplains(serialize(m), &msg));
    EXPECT_NE(msg.find("has no input"), std::string::npos) << msg;

    onnx::ModelProto o = officialTiny();
    o.mutable_graph()->mutable_node(3)->clear_output();
    EXPECT_FALSE(loadsOrExplains(serialize(o), &msg));
    EXPECT_NE(msg.find("has no output"), std::string::npos) << msg;
}

TEST(Mlsd_HostileModel, pad_with_an_unknown_mode)
{
    onnx::ModelProto m = officialTiny();
    bool changed = false;
    for (auto& n : *m.mutable_graph()->mutable_node())
        if (n.op_type() == "Pad" && !changed)
        {
            onnx::AttributeProto* a = n.add_attribute();
            a->set_name("mode");
            a->set_type(onnx::AttributeProto::STRING);
            a->set_s("coFlaant");  // what the fuzzer made of "constant"
            changed = true;
        }
    ASSERT_TRUE(changed);
    std::string msg;
    EXPECT_FALSE(loadsOrExplains(serialize(m), &msg));
    EXPECT_NE(msg.find("has mode 'coFlaant'"), std::string::npos) << msg;
}

// Regression (its input is kept in fuzz/corpus/model_loader): the constant that tf2onnx splits
// and concatenates into the Pads' pads, holding INT64_MAX. Folding it went through a double, and
// 2^63 cast back to int64 is undefined (UBSan stopped there); a pad no image can have, or a NaN
// in a float one, must be refused by name.
TEST(Mlsd_HostileModel, pads_beyond_any_image_or_not_a_number)
{
    for (int variant = 0; variant < 2; variant++)
    {
        onnx::ModelProto m = officialTiny();
        std::string splitInput;
        for (const auto& n : m.graph().node())
            if (n.op_type() == "Split" && splitInput.empty()) splitInput = n.input(0);
        ASSERT_FALSE(splitInput.empty());
        bool changed = false;
        for (auto& t : *m.mutable_graph()->mutable_initializer())
        {
            if (t.name() != splitInput || changed)
                continue;
            ASSERT_EQ(t.data_type(), int(onnx::TensorProto::INT64));
            ASSERT_EQ(t.dims_size(), 1);
            ASSERT_EQ(t.dims(0), 8);
            std::string raw(8 * 8, '\0');
            if (variant == 0)
            {
                std::vector<int64_t> v{0, 0, 0, 0, 0, std::numeric_limits<int64_t>::max(), 1, 0};
                memcpy(&raw[0], v.data(), raw.size());
            }
            else
            {
                std::vector<float> v{0, 0, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 1, 0};
                raw.resize(8 * 4);
                memcpy(&raw[0], v.data(), raw.size());
                t.set_data_type(onnx::TensorProto::FLOAT);
            }
            t.set_raw_data(raw);
            changed = true;
        }
        ASSERT_TRUE(changed);
        std::string msg;
        EXPECT_FALSE(loadsOrExplains(serialize(m), &msg)) << variant;
        EXPECT_NE(msg.find("not a usable integer"), std::string::npos) << msg;
    }
}

// Regression (its input is kept in fuzz/corpus/model_loader): two initializers of one name,
// a 3x3 and a 1x1 weight; the loader checked a Conv against one and cv::dnn built it from the
// other, and asserted at the first forward pass.
TEST(Mlsd_HostileModel, a_tensor_name_defined_twice)
{
    std::string msg;
    onnx::ModelProto w = officialTiny();
    auto* g = w.mutable_graph();
    std::string weight3x3, weight1x1;
    for (const auto& t : g->initializer())
        if (t.dims_size() == 4 && t.dims(2) == 3 && weight3x3.empty()) weight3x3 = t.name();
        else if (t.dims_size() == 4 && t.dims(2) == 1 && weight1x1.empty()) weight1x1 = t.name();
    ASSERT_FALSE(weight3x3.empty() || weight1x1.empty());
    for (auto& t : *g->mutable_initializer())
        if (t.name() == weight1x1) t.set_name(weight3x3);
    EXPECT_FALSE(loadsOrExplains(serialize(w), &msg));
    EXPECT_NE(msg.find("tensor '" + weight3x3 + "' is defined twice"), std::string::npos) << msg;

    // A node that writes a name an earlier node wrote.
    onnx::ModelProto o = officialTiny();
    g = o.mutable_graph();
    g->mutable_node(12)->set_output(0, g->node(10).output(0));
    EXPECT_FALSE(loadsOrExplains(serialize(o), &msg));
    EXPECT_NE(msg.find("writes '" + g->node(10).output(0) + "', which is already defined"), std::string::npos) << msg;
}

TEST(Mlsd_HostileModel, cycle_and_dangling_input)
{
    onnx::ModelProto cyc = officialTiny();
    auto* g = cyc.mutable_graph();
    // The first Conv reads the output of a node further down: a cycle.
    for (int i = 0; i < g->node_size(); i++)
        if (g->node(i).op_type() == "Conv")
        {
            g->mutable_node(i)->set_input(0, g->node(g->node_size() - 5).output(0));
            break;
        }
    std::string msg;
    EXPECT_FALSE(loadsOrExplains(serialize(cyc), &msg));
    EXPECT_NE(msg.find("no earlier node produces"), std::string::npos) << msg;

    onnx::ModelProto dang = officialTiny();
    dang.mutable_graph()->mutable_node(10)->set_input(0, "nothing_makes_this");
    EXPECT_FALSE(loadsOrExplains(serialize(dang), &msg));
    EXPECT_NE(msg.find("nothing_makes_this"), std::string::npos) << msg;
}

TEST(Mlsd_HostileModel, changed_input_shapes)
{
    // tf2onnx wrote the Resize sizes for 320: a declared 640 input contradicts them.
    onnx::ModelProto big = officialTiny();
    auto* dims = big.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->mutable_shape();
    dims->mutable_dim(1)->set_dim_value(640);
    dims->mutable_dim(2)->set_dim_value(640);
    std::string msg;
    EXPECT_FALSE(loadsOrExplains(serialize(big), &msg));
    EXPECT_NE(msg.find("do not match its declared input size"), std::string::npos) << msg;

    // Running at another size is Params::inputSize: the network is fully convolutional.
    Params p;
    p.inputSize = Size(640, 640);
    Ptr<cv::mlsd::LineSegmentDetector> lsd = tinyDetector(p);
    std::vector<Vec4f> lines;
    Mat img = imread(findDataFile("images/building.jpg"), IMREAD_COLOR);
    lsd->detect(img, lines);
    EXPECT_GT(lines.size(), 20u);
    expectValidLines(lines, img.size(), "640 input");
    p.inputSize = Size(600, 600);
    EXPECT_THROW(lsd->setParams(p), cv::Exception);

    // Other channel counts and a dynamic size are refused.
    onnx::ModelProto ch = officialTiny();
    ch.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(3)->set_dim_value(5);
    EXPECT_FALSE(loadsOrExplains(serialize(ch), &msg));
    EXPECT_NE(msg.find("must be [1,S,S,4]"), std::string::npos) << msg;
    onnx::ModelProto dyn = officialTiny();
    dyn.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(1)->set_dim_param("H");
    EXPECT_FALSE(loadsOrExplains(serialize(dyn), &msg));
    EXPECT_NE(msg.find("dynamic sizes"), std::string::npos) << msg;
}

TEST(Mlsd_HostileModel, foreign_operator_is_refused)
{
    onnx::ModelProto m = officialTiny();
    for (auto& n : *m.mutable_graph()->mutable_node())
        if (n.op_type() == "Relu") { n.set_op_type("LeakyRelu"); break; }
    std::string msg;
    EXPECT_FALSE(loadsOrExplains(serialize(m), &msg));
    EXPECT_NE(msg.find("LeakyRelu"), std::string::npos) << msg;
}

std::vector<Mat> sharedImages()
{
    std::vector<Mat> r;
    for (const char* n : {"building.jpg", "home.jpg", "sudoku.png", "box_in_scene.png", "board.jpg"})
        r.push_back(imread(findDataFile(std::string("images/") + n), IMREAD_COLOR));
    return r;
}

// Runs 8 threads, thread t detecting on every image @p rounds times (starting at image t) with
// the detector @p detectorFor(t) gives; returns how many results differ from @p expected.
// A thread that throws counts as one more failure in @p failures.
int mismatchesInEightThreads(const std::vector<Mat>& images, const std::vector<std::vector<Vec4f> >& expected,
                             const std::function<Ptr<cv::mlsd::LineSegmentDetector>(int)>& detectorFor, int rounds,
                             int& failures)
{
    std::atomic<int> mismatches(0), failed(0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 8; t++)
        threads.emplace_back([&, t]() {
            try
            {
                Ptr<cv::mlsd::LineSegmentDetector> lsd = detectorFor(t);
                for (int k = 0; k < rounds; k++)
                    for (size_t i = 0; i < images.size(); i++)
                    {
                        const size_t j = (i + t) % images.size();
                        std::vector<Vec4f> lines;
                        lsd->detect(images[j], lines);
                        if (lines != expected[j]) mismatches++;
                    }
            }
            catch (...) { failed++; }
        });
    for (std::thread& th : threads) th.join();
    failures = failed.load();
    return mismatches.load();
}

// In each precision (the AMX tile state is per thread: BF16 sets it up on every thread it runs).
TEST(Mlsd_Concurrency, eight_threads_with_own_detectors_match_sequential)
{
    const std::vector<Mat> images = sharedImages();
    for (int precision : precisions())
    {
        SCOPED_TRACE("precision " + std::to_string(precision));
        const Params p = withPrecision(precision);
        Ptr<cv::mlsd::LineSegmentDetector> seq = tinyDetector(p);
        std::vector<std::vector<Vec4f> > expected(images.size());
        for (size_t i = 0; i < images.size(); i++) seq->detect(images[i], expected[i]);
        int failures = 0;
        const int mismatches = mismatchesInEightThreads(images, expected, [&](int) { return tinyDetector(p); }, 3, failures);
        EXPECT_EQ(mismatches, 0);
        EXPECT_EQ(failures, 0);
    }
}

TEST(Mlsd_Concurrency, one_detector_shared_by_eight_threads_is_serialised)
{
    const std::vector<Mat> images = sharedImages();
    Ptr<cv::mlsd::LineSegmentDetector> shared = tinyDetector();
    std::vector<std::vector<Vec4f> > expected(images.size());
    for (size_t i = 0; i < images.size(); i++) shared->detect(images[i], expected[i]);
    int failures = 0;
    const int mismatches = mismatchesInEightThreads(images, expected, [&](int) { return shared; }, 1, failures);
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(failures, 0);
}

TEST(Mlsd_Determinism, bit_identical_across_runs_and_thread_counts)
{
    const std::vector<Mat> images = sharedImages();
    const int threadsBefore = getNumThreads();
    for (int precision : precisions())
    for (const char* model : {"mlsd_320x320_tiny.onnx", "mlsd_512x512_large.onnx"})
    {
        SCOPED_TRACE("precision " + std::to_string(precision));
        Ptr<cv::mlsd::LineSegmentDetector> lsd = cv::mlsd::createLineSegmentDetector(findModel(model), withPrecision(precision));
        for (size_t i = 0; i < images.size(); i++)
        {
            std::vector<Vec4f> a, b, c;
            std::vector<float> sa, sc;
            setNumThreads(threadsBefore);
            lsd->detectWithScores(images[i], a, sa);
            lsd->detect(images[i], b);
            setNumThreads(1);
            lsd->detectWithScores(images[i], c, sc);
            setNumThreads(threadsBefore);
            EXPECT_EQ(a, b) << model << " image " << i << ": two runs differ";
            EXPECT_EQ(a, c) << model << " image " << i << ": 1 thread differs from " << threadsBefore;
            EXPECT_EQ(sa, sc) << model << " image " << i;
        }
    }
}

// Resident set size in KiB, or -1 where the platform has no /proc/self/statm.
long residentKiB()
{
#if defined(__linux__)
    std::ifstream f("/proc/self/statm");
    long pages = 0, resident = 0;
    if (f >> pages >> resident)
        return resident * 4;  // 4 KiB pages
#endif
    return -1;
}

TEST(Mlsd_Memory, rss_stays_flat_over_many_detections)
{
    if (residentKiB() < 0)
        MLSD_SKIP("no /proc/self/statm on this platform to read the RSS from");
    const char* env = std::getenv("MLSD_RSS_ITERATIONS");
    const int iterations = env ? std::max(100, std::atoi(env)) : 1000;
    Ptr<cv::mlsd::LineSegmentDetector> lsd = tinyDetector();
    Mat img = imread(findDataFile("images/home.jpg"), IMREAD_COLOR);
    std::vector<Vec4f> lines;
    for (int i = 0; i < 50; i++) lsd->detect(img, lines);  // warm-up: buffers, allocator pools
    const long before = residentKiB();
    for (int i = 0; i < iterations; i++) lsd->detect(img, lines);
    const long after = residentKiB();
    std::printf("[ rss ] %d detect() calls: RSS %ld KiB -> %ld KiB (%+ld KiB)\n", iterations, before, after, after - before);
    EXPECT_LT(after - before, 8 * 1024) << "RSS grew by " << (after - before) << " KiB";
}

}} // namespace
