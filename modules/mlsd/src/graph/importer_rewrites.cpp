// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The importer rewrites (graph normalisation): the released M-LSD ONNX files (tf2onnx 1.8.5,
// opset 11) use constructs that OpenCV 4.6's ONNX importer does not map. Rather than ask users to
// edit the files, the loader rewrites the parsed graph in memory into an equivalent one the
// importer accepts (the speed rewrites, which the importer does not need, are
// graph/speed_rewrites.cpp). Every rewrite runs on every OpenCV 4 version, so that one graph, and
// the same lines, come out of each; what each version's importer would do without it is measured
// by tools/importer_probe.py (each construct alone, as the files spell it, through that version's
// importer; 4.6 = Debian 12, 4.10 = scripts/opencv_build.sh 4.10):
//
//  1. Constant nodes become initializers (one place to look constants up; every rewrite below
//     and the speed rewrites read constants there). Design, any version.
//  2. NHWC input: the official graph takes [1,S,S,4] and transposes to NCHW after two scalar
//     ops; the input is declared NCHW and the Transpose dropped, so the caller feeds the blob
//     cv::dnn works in and the aspect ratio or size can change without touching the graph.
//     Design, any version.
//  3. Output cut: the official outputs are an in-graph 3x3 max-suppression (Equal, Cast, Mul)
//     and Slices over axes [0,2,3,1]. The graph is cut at the 16-map tensor they read,
//     [1,16,S/2,S/2], and the suppression is done in decoding.cpp (with top-K and thresholds
//     there), so both the official and a PyTorch export end in the same output. 4.6 refuses the
//     Slice (it asserts consecutive, increasing axes); 4.10 maps it. Kept on both: design.
//  4. Split and Concat of constants (the Pad amounts) are folded. 4.6 and 4.10 both refuse the
//     Split ("inputs.size() == 1" in Slice's getMemoryShapes). Needed on both.
//  5. Clip with min/max as inputs (opset 11) becomes Clip with min/max attributes. 4.6 refuses
//     it (it reads attributes and asserts one input); 4.10 maps it, to the same ReLU6 layer the
//     attribute form gives. Kept on both: routeFastConvolutions fuses a Clip(0, 6) by these
//     attributes, and the net is the same layer either way.
//  6. Resize whose sizes come from Shape -> Slice -> Concat(hw) gets constant scales
//     (hw / input hw). Both importers run it, but with hw the constant of the file's own input
//     size: fed another size they give the wrong output size. Needed on both (and later: the
//     file holds that constant).
//  7. Pad's omitted or zero fill-value input (PyTorch exports) is dropped. 4.6 refuses an
//     omitted one (it looks the empty name up as a constant); 4.10 maps it. Kept on both:
//     padIntoConvolution folds only a Pad of two inputs into the convolution.
//  8. Nodes and initializers nothing reads any more are dropped, with the stale value_info.
//     Design, any version.
// None costs the network anything (each leaves the layers the importer would make, or fewer),
// and they run once, at load. OpenCV 5's importer is another matter (doc/opencv5.md).

#include "../precomp.hpp"
#include "graph_rewrites.hpp"
#include "onnx_graph.hpp"

#include <onnx/onnx_pb.h>

#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace cv {
namespace mlsd {
namespace detail {

namespace {

using namespace graph;

// M-LSD graphs have 100-200 nodes; a bound keeps hostile files from costing unbounded time.
const int kMaxNodes = 20000;

class Normalizer
{
public:
    Normalizer(onnx::ModelProto& m, const std::string& modelName) : model(m), graph(*m.mutable_graph()), modelName(modelName) {}

    ModelInfo run()
    {
        if (!model.has_graph() || graph.node_size() == 0)
            fail(modelName, "the ONNX model has no graph nodes");
        if (graph.node_size() > kMaxNodes)
            fail(modelName, "the graph has " + std::to_string(graph.node_size()) + " nodes, far more than M-LSD's");
        checkArity();
        constantsToInitializers();
        checkInitializers();
        indexConstants();
        checkTopology();
        checkConvolutions();
        findInput();
        if (inputNHWC)
            dropInputTranspose();
        cutAtMapOutput();
        prune();
        foldConstantSplitConcat();
        clipInputsToAttributes();
        padDropDefaultValue();
        resizeSizesToScales();
        prune();
        graph.clear_value_info();
        checkOperators();
        checkChannels();
        countWeights();
        return info;
    }

private:
    onnx::ModelProto& model;
    onnx::GraphProto& graph;
    std::string modelName;
    Initializers consts;
    std::string inputName;
    bool inputNHWC = false;
    ModelInfo info;

    // Every rewrite below reads a node's first input and first output: a node without them (no
    // operator M-LSD uses has none, but Constant's inputs) is refused before any of them runs
    // (a Transpose without inputs on the way to an output, for one).
    void checkArity()
    {
        for (const auto& n : graph.node())
            if (n.output_size() < 1 || n.output(0).empty() || (n.op_type() != "Constant" && n.input_size() < 1))
                fail(modelName, "node '" + n.name() + "' (" + n.op_type() + ") has no " +
                               (n.output_size() < 1 || n.output(0).empty() ? "output" : "input"));
    }

    void constantsToInitializers()
    {
        auto* nodes = graph.mutable_node();
        for (int i = 0; i < nodes->size();)
        {
            const onnx::NodeProto& n = nodes->Get(i);
            if (n.op_type() == "Constant")
            {
                const onnx::AttributeProto* a = findAttr(n, "value");
                if (!a || !a->has_t() || n.output_size() != 1)
                    fail(modelName, "Constant node '" + n.name() + "' has no tensor value");
                onnx::TensorProto* t = graph.add_initializer();
                *t = a->t();
                t->set_name(n.output(0));
                nodes->DeleteSubrange(i, 1);
            }
            else
                i++;
        }
    }

    // Every constant's stored data must match its declared shape and type before anything reads
    // it: a tensor that declares a huge shape over a few bytes would otherwise make cv::dnn
    // allocate (or read) what is not there.
    void checkInitializers()
    {
        for (const auto& t : graph.initializer())
        {
            if (t.data_location() == onnx::TensorProto::EXTERNAL || t.external_data_size() > 0)
                fail(modelName, "tensor '" + t.name() + "' keeps its data in an external file; not supported");
            const int64_t n = elementCount(t, modelName);
            size_t stored = 0, elem = 0;
            switch (t.data_type())
            {
            case onnx::TensorProto::FLOAT: elem = 4; stored = t.has_raw_data() ? t.raw_data().size() : size_t(t.float_data_size()) * 4; break;
            case onnx::TensorProto::INT64: elem = 8; stored = t.has_raw_data() ? t.raw_data().size() : size_t(t.int64_data_size()) * 8; break;
            case onnx::TensorProto::INT32: elem = 4; stored = t.has_raw_data() ? t.raw_data().size() : size_t(t.int32_data_size()) * 4; break;
            default:
                fail(modelName, "tensor '" + t.name() + "' has data type " + std::to_string(t.data_type()) +
                           "; M-LSD graphs hold float32, int64 and int32 constants only");
            }
            if (stored != size_t(n) * elem)
                fail(modelName, "tensor '" + t.name() + "' declares " + std::to_string(n) + " values but stores " +
                           std::to_string(stored / elem) + " (truncated or corrupt file?)");
        }
    }

    // What is left must be operators of an M-LSD network (MobileNetV2 encoder, convolutional
    // decoder): anything else is not M-LSD, and is refused here rather than handed to the importer.
    void checkOperators()
    {
        static const std::set<std::string> allowed = {
            "Conv", "Relu", "Clip", "Add", "Sub", "Mul", "Div", "Concat", "Pad", "Resize", "Upsample",
            "BatchNormalization", "Sigmoid", "MaxPool", "AveragePool", "Identity", "Split"};
        for (const auto& n : graph.node())
        {
            if (!allowed.count(n.op_type()) || (!n.domain().empty() && n.domain() != "ai.onnx"))
                fail(modelName, "node '" + n.name() + "' is a " + n.op_type() + ", which M-LSD graphs do not use (not an M-LSD model?)");
            // An attribute given twice: OpenCV's importer takes the last, the rewrites here read
            // the first (findAttr), so the two would build different layers.
            std::set<std::string> names;
            for (const auto& a : n.attribute())
                if (!names.insert(a.name()).second)
                    fail(modelName, n.op_type() + " node '" + n.name() + "' gives its attribute '" + a.name() + "' twice");
            // The importer passes any mode on, and cv::dnn's padding layer refuses an unknown one
            // only at the first forward pass.
            const onnx::AttributeProto* mode = n.op_type() == "Pad" ? findAttr(n, "mode") : nullptr;
            if (mode && mode->s() != "constant" && mode->s() != "reflect" && mode->s() != "edge")
                fail(modelName, "Pad node '" + n.name() + "' has mode '" + mode->s() + "' (ONNX defines constant, reflect and edge)");
        }
    }

    // Channels of every NCHW tensor that can be followed from the input, so that each Conv reads as
    // many as its weight expects (times its groups): the importer's shape inference does not check
    // it, and cv::dnn's convolution asserts at the first forward pass.
    void checkChannels()
    {
        std::unordered_map<std::string, int64_t> ch;
        ch[inputName] = info.inputChannels;
        auto known = [&ch](const std::string& t) { return ch.count(t) != 0; };
        for (const auto& n : graph.node())
        {
            const std::string& op = n.op_type();
            if (!known(n.input(0)))
                continue;
            const int64_t in = ch[n.input(0)];
            int64_t out = -1;
            if (op == "Conv")
            {
                const onnx::TensorProto& wt = *consts[n.input(1)];
                const onnx::AttributeProto* group = findAttr(n, "group");
                const int64_t groups = group ? group->i() : 1;
                if (wt.dims(1) * groups != in)
                    fail(modelName, "Conv node '" + n.name() + "' reads " + std::to_string(in) + " channels, but its weight expects " +
                                   std::to_string(wt.dims(1)) + " x " + std::to_string(groups) + " group(s)");
                out = wt.dims(0);
            }
            else if (op == "Concat")
            {
                const onnx::AttributeProto* axis = findAttr(n, "axis");
                if (!axis || axis->i() != 1)
                    continue;
                out = 0;
                for (const auto& i : n.input())
                    out = (out >= 0 && known(i)) ? out + ch[i] : -1;
            }
            else if (op == "Relu" || op == "Clip" || op == "Sigmoid" || op == "BatchNormalization" || op == "MaxPool" ||
                     op == "AveragePool" || op == "Identity" || op == "Pad" || op == "Resize" || op == "Upsample" ||
                     op == "Add" || op == "Sub" || op == "Mul" || op == "Div")
                out = in;  // element-wise or spatial (the second operand of Add & co. broadcasts or agrees)
            if (out >= 0)
                ch[n.output(0)] = out;
        }
    }

    // Every Conv has a constant weight of a sane shape, and attributes that agree with it.
    void checkConvolutions()
    {
        for (const auto& n : graph.node())
        {
            if (n.op_type() != "Conv")
                continue;
            if (n.input_size() < 2 || !isConst(n.input(1)) || consts[n.input(1)]->dims_size() != 4)
                fail(modelName, "Conv node '" + n.name() + "' has no constant 4-D weight");
            const onnx::TensorProto& wt = *consts[n.input(1)];
            for (int64_t d : wt.dims())
                if (d <= 0 || d > 4096)
                    fail(modelName, "Conv node '" + n.name() + "' has a weight of an implausible shape");
            if (n.input_size() > 2 && !n.input(2).empty() &&
                (!isConst(n.input(2)) || elementCount(*consts[n.input(2)], modelName) != wt.dims(0)))
                fail(modelName, "Conv node '" + n.name() + "' has a bias that does not match its weight");
            for (const char* a : {"strides", "dilations"})
                for (int64_t v : intsAttr(n, a, {1, 1}))
                    if (v <= 0 || v > 64)
                        fail(modelName, std::string("Conv node '") + n.name() + "' has an implausible " + a);
            for (int64_t v : intsAttr(n, "pads", {0, 0, 0, 0}))
                if (v < 0 || v > 64)
                    fail(modelName, "Conv node '" + n.name() + "' has implausible pads");
            // cv::dnn's shape inference takes these as given and only its convolution's finalize()
            // asserts on them, at the first forward pass.
            const std::vector<int64_t> kernel = intsAttr(n, "kernel_shape", {wt.dims(2), wt.dims(3)});
            if (kernel != std::vector<int64_t>{wt.dims(2), wt.dims(3)})
                fail(modelName, "Conv node '" + n.name() + "' declares a kernel_shape that differs from its weight's");
            if (intsAttr(n, "strides", {1, 1}).size() != 2 || intsAttr(n, "dilations", {1, 1}).size() != 2 ||
                intsAttr(n, "pads", {0, 0, 0, 0}).size() != 4)
                fail(modelName, "Conv node '" + n.name() + "' has strides, dilations or pads of the wrong length");
            const onnx::AttributeProto* group = findAttr(n, "group");
            if (group && (group->i() < 1 || wt.dims(0) % group->i() != 0))
                fail(modelName, "Conv node '" + n.name() + "' has a group count that does not divide its outputs");
        }
    }

    void indexConstants() { consts = initializers(graph); }

    bool isConst(const std::string& name) const { return consts.count(name) != 0; }

    // Nodes must be topologically sorted and every tensor defined once (the ONNX rules); this
    // also rejects cycles and inputs that nothing produces, which the importer would otherwise
    // meet half-way. A name defined twice would let the checks here read one tensor and cv::dnn
    // another (two initializers 'w', a node output named like a constant).
    void checkTopology()
    {
        std::unordered_set<std::string> known;
        for (const auto& t : graph.initializer())
            if (!known.insert(t.name()).second)
                fail(modelName, "tensor '" + t.name() + "' is defined twice");
        // A graph input may also be listed as an initializer (its default value).
        for (const auto& in : graph.input()) known.insert(in.name());
        known.insert("");  // an omitted optional input or output
        for (const auto& n : graph.node())
        {
            for (const auto& in : n.input())
                if (!known.count(in))
                    fail(modelName, "node '" + n.name() + "' (" + n.op_type() + ") reads '" + in +
                                   "', which no earlier node produces (dangling input or a cycle)");
            for (const auto& out : n.output())
                if (!known.insert(out).second && !out.empty())
                    fail(modelName, "node '" + n.name() + "' (" + n.op_type() + ") writes '" + out +
                                   "', which is already defined");
        }
        for (const auto& out : graph.output())
            if (!known.count(out.name()))
                fail(modelName, "graph output '" + out.name() + "' is produced by no node");
    }

    void findInput()
    {
        const onnx::ValueInfoProto* input = nullptr;
        int count = 0;
        for (const auto& in : graph.input())
            if (!isConst(in.name())) { input = &in; count++; }
        if (count != 1)
            fail(modelName, "expected one image input, the graph has " + std::to_string(count) + " (not an M-LSD model?)");
        inputName = input->name();
        std::vector<int64_t> d = tensorShape(*input);
        auto isCh = [](int64_t c) { return c == 3 || c == 4; };
        if (d.size() != 4)
            fail(modelName, "input '" + inputName + "' is not a 4-D image tensor (not an M-LSD model?)");
        if (d[0] != 1 && d[0] != -1)
            fail(modelName, "input '" + inputName + "' has batch size " + std::to_string(d[0]) + "; only 1 is supported");
        if (isCh(d[1]) && d[2] > 0 && d[3] > 0)
        {
            info.inputChannels = int(d[1]);
            info.inputSize = Size(int(d[3]), int(d[2]));
        }
        else if (isCh(d[3]) && d[1] > 0 && d[2] > 0)
        {
            inputNHWC = true;
            info.inputChannels = int(d[3]);
            info.inputSize = Size(int(d[2]), int(d[1]));
        }
        else
            fail(modelName, "input '" + inputName + "' must be [1,S,S,4] (NHWC), [1,4,S,S] or [1,3,S,S] (NCHW) "
                       "with fixed sizes; the graph declares another shape (dynamic sizes are not supported)");
        if (info.inputSize.width % 32 || info.inputSize.height % 32 ||
            info.inputSize.width > 4096 || info.inputSize.height > 4096)
            fail(modelName, "input size " + std::to_string(info.inputSize.width) + "x" + std::to_string(info.inputSize.height) +
                       " is not a multiple of 32 up to 4096, as M-LSD's encoder needs");
        onnx::ValueInfoProto* mut = nullptr;
        for (auto& in : *graph.mutable_input())
            if (in.name() == inputName) mut = &in;
        setTensorShape(*mut, {1, info.inputChannels, info.inputSize.height, info.inputSize.width});
    }

    // Scalar element-wise ops commute with a transpose, so the Transpose that follows them can go.
    void dropInputTranspose()
    {
        std::string cur = inputName;
        for (int step = 0; step < 8; step++)
        {
            std::vector<onnx::NodeProto*> c = consumers(graph, cur);
            if (c.size() != 1)
                break;
            onnx::NodeProto* n = c[0];
            const std::string& op = n->op_type();
            if (op == "Transpose")
            {
                if (intsAttr(*n, "perm", {}) != std::vector<int64_t>{0, 3, 1, 2})
                    break;
                std::string out = n->output(0), in = n->input(0);
                for (int i = 0; i < graph.node_size(); i++)
                    if (&graph.node(i) == n) { graph.mutable_node()->DeleteSubrange(i, 1); break; }
                renameInputs(graph, out, in);
                return;
            }
            bool scalarOp = (op == "Mul" || op == "Sub" || op == "Add" || op == "Div") && n->input_size() == 2 &&
                            n->input(0) == cur && isConst(n->input(1)) && elementCount(*consts[n->input(1)], modelName) == 1;
            if (!scalarOp)
                break;
            cur = n->output(0);
        }
        fail(modelName, "NHWC input '" + inputName + "' is not followed by scalar ops and a Transpose to NCHW, "
                   "as in the official export; this layout is not supported");
    }

    // The official graph's outputs read the 16-map tensor through Slice (+ Transpose); a PyTorch
    // export outputs that tensor itself.
    void cutAtMapOutput()
    {
        std::map<std::string, const onnx::ValueInfoProto*> outs;
        for (const auto& o : graph.output()) outs[o.name()] = &o;
        std::string mapTensor;
        if (outs.count("offsets") && outs.count("scores"))
        {
            info.officialLayout = true;
            const onnx::NodeProto* n = producer(graph, "offsets");
            while (n && n->op_type() == "Transpose")
                n = producer(graph, n->input(0));
            if (!n || n->op_type() != "Slice" || n->input_size() < 4 || !isConst(n->input(1)) || !isConst(n->input(3)))
                fail(modelName, "output 'offsets' is not a channel slice of the map tensor as in the official export");
            // Channels 8..11 (start dx, dy, end dx, dy) on NCHW axis 1.
            std::vector<double> starts = tensorValues(*consts[n->input(1)], modelName);
            std::vector<double> axes = tensorValues(*consts[n->input(3)], modelName);
            bool ok = false;
            for (size_t i = 0; i < axes.size() && i < starts.size(); i++)
                if (axes[i] == 1 && starts[i] == 8) ok = true;
            if (!ok)
                fail(modelName, "output 'offsets' does not read channels 8..11 of the map tensor");
            mapTensor = n->input(0);
        }
        else if (graph.output_size() == 1)
            mapTensor = graph.output(0).name();
        else
            fail(modelName, "expected the outputs 'scores' and 'offsets' (official export) or one [1,16,S/2,S/2] "
                       "map output (PyTorch export); not an M-LSD model?");
        info.outputName = mapTensor;
        graph.clear_output();
        onnx::ValueInfoProto* o = graph.add_output();
        o->set_name(mapTensor);
        o->mutable_type()->mutable_tensor_type()->set_elem_type(onnx::TensorProto::FLOAT);
        setTensorShape(*o, {1, 16, info.inputSize.height / 2, info.inputSize.width / 2});
    }

    // Split(const) and Concat(all const) -> initializers (the official Pad amounts).
    void foldConstantSplitConcat()
    {
        auto* nodes = graph.mutable_node();
        for (int i = 0; i < nodes->size();)
        {
            const onnx::NodeProto& n = nodes->Get(i);
            bool folded = false;
            if (n.op_type() == "Split" && n.input_size() == 1 && isConst(n.input(0)))
            {
                const onnx::TensorProto& src = *consts[n.input(0)];
                if (src.dims_size() != 1)
                    fail(modelName, "Split of a constant that is not 1-D is not supported");
                std::vector<double> v = tensorValues(src, modelName);
                std::vector<int64_t> parts = intsAttr(n, "split", {});
                if (parts.empty())
                    parts.assign(n.output_size(), int64_t(v.size()) / std::max(1, n.output_size()));
                size_t off = 0;
                if (int(parts.size()) != n.output_size())
                    fail(modelName, "Split node '" + n.name() + "' has inconsistent parts");
                for (int k = 0; k < n.output_size(); k++)
                {
                    if (parts[k] < 0 || off + size_t(parts[k]) > v.size())
                        fail(modelName, "Split node '" + n.name() + "' splits past its input");
                    *graph.add_initializer() = makeTensor(n.output(k), src.data_type(),
                                                      std::vector<double>(v.begin() + off, v.begin() + off + parts[k]),
                                                      modelName);
                    off += size_t(parts[k]);
                }
                folded = true;
            }
            else if (n.op_type() == "Concat" && n.input_size() > 0)
            {
                bool allConst = true;
                for (const auto& in : n.input()) allConst = allConst && isConst(in);
                if (allConst)
                {
                    std::vector<double> v;
                    int type = consts[n.input(0)]->data_type();
                    for (const auto& in : n.input())
                    {
                        if (consts[in]->dims_size() != 1)
                            { allConst = false; break; }
                        if (consts[in]->data_type() != type)
                            fail(modelName, "Concat node '" + n.name() + "' joins constants of different types");
                        std::vector<double> part = tensorValues(*consts[in], modelName);
                        v.insert(v.end(), part.begin(), part.end());
                    }
                    if (allConst)
                    {
                        *graph.add_initializer() = makeTensor(n.output(0), type, v, modelName);
                        folded = true;
                    }
                }
            }
            if (folded)
            {
                nodes->DeleteSubrange(i, 1);
                indexConstants();
            }
            else
                i++;
        }
    }

    // Pad's optional third input (the fill value): OpenCV 4.6's importer reads it as a blob even
    // when it is omitted (""), as PyTorch's opset-11 export writes it. Zero is the default fill.
    void padDropDefaultValue()
    {
        for (auto& n : *graph.mutable_node())
        {
            if (n.op_type() != "Pad" || n.input_size() < 3)
                continue;
            const std::string& v = n.input(2);
            if (!v.empty())
            {
                if (!isConst(v))
                    fail(modelName, "Pad node '" + n.name() + "' has a computed fill value; not supported");
                std::vector<double> fill = tensorValues(*consts[v], modelName);
                if (fill.size() > 1 || (fill.size() == 1 && fill[0] != 0))
                    continue;  // a real fill value: left to the importer
            }
            n.mutable_input()->DeleteSubrange(2, n.input_size() - 2);
        }
    }

    void clipInputsToAttributes()
    {
        for (auto& n : *graph.mutable_node())
        {
            if (n.op_type() != "Clip" || n.input_size() < 2)
                continue;
            const char* names[] = {"", "min", "max"};
            for (int k = 1; k < n.input_size(); k++)
            {
                if (n.input(k).empty())
                    continue;
                if (!isConst(n.input(k)))
                    fail(modelName, "Clip node '" + n.name() + "' has a computed bound; not supported");
                std::vector<double> v = tensorValues(*consts[n.input(k)], modelName);
                if (v.size() != 1)
                    fail(modelName, "Clip node '" + n.name() + "' has a non-scalar bound");
                onnx::AttributeProto* a = n.add_attribute();
                a->set_name(names[k]);
                a->set_type(onnx::AttributeProto::FLOAT);
                a->set_f(float(v[0]));
            }
            n.mutable_input()->DeleteSubrange(1, n.input_size() - 1);
        }
    }

    // Spatial size (height, width) of every NCHW tensor, from the input through the ops that
    // change it; enough to turn Resize target sizes into scale factors.
    std::unordered_map<std::string, std::pair<int64_t, int64_t>> spatialSizes()
    {
        std::unordered_map<std::string, std::pair<int64_t, int64_t>> hw;
        hw[inputName] = std::make_pair(int64_t(info.inputSize.height), int64_t(info.inputSize.width));
        for (const auto& n : graph.node())
        {
            if (n.input_size() == 0 || n.output_size() == 0 || !hw.count(n.input(0)))
                continue;
            std::pair<int64_t, int64_t> s = hw[n.input(0)];
            const std::string& op = n.op_type();
            if (op == "Conv" || op == "MaxPool" || op == "AveragePool")
            {
                std::vector<int64_t> k = intsAttr(n, "kernel_shape", {});
                if (k.empty() && op == "Conv" && n.input_size() > 1 && isConst(n.input(1)) && consts[n.input(1)]->dims_size() == 4)
                    k = {consts[n.input(1)]->dims(2), consts[n.input(1)]->dims(3)};
                if (k.size() != 2)
                    continue;
                std::vector<int64_t> st = intsAttr(n, "strides", {1, 1}), dl = intsAttr(n, "dilations", {1, 1});
                std::vector<int64_t> p = intsAttr(n, "pads", {0, 0, 0, 0});
                const onnx::AttributeProto* ap = findAttr(n, "auto_pad");
                bool same = ap && (ap->s() == "SAME_UPPER" || ap->s() == "SAME_LOWER");
                if (st.size() != 2 || dl.size() != 2 || p.size() != 4 || st[0] <= 0 || st[1] <= 0)
                    continue;
                // Pools are not checked as Conv is (checkConvolutions): a size beyond any image
                // is not followed, rather than overflow the arithmetic below.
                bool plausible = true;
                for (const std::vector<int64_t>* v : {&k, &st, &dl, &p})
                    for (int64_t x : *v)
                        plausible = plausible && x >= 0 && x <= 4096;
                if (!plausible)
                    continue;
                if (same)
                    s = std::make_pair((s.first + st[0] - 1) / st[0], (s.second + st[1] - 1) / st[1]);
                else
                    s = std::make_pair((s.first + p[0] + p[2] - dl[0] * (k[0] - 1) - 1) / st[0] + 1,
                                       (s.second + p[1] + p[3] - dl[1] * (k[1] - 1) - 1) / st[1] + 1);
            }
            else if (op == "Pad" && n.input_size() > 1 && isConst(n.input(1)))
            {
                std::vector<double> p = tensorValues(*consts[n.input(1)], modelName);
                if (p.size() == 8)
                {
                    const std::string what = "Pad node '" + n.name() + "'";
                    s = std::make_pair(s.first + integerValue(p[2], what, modelName) + integerValue(p[6], what, modelName),
                                       s.second + integerValue(p[3], what, modelName) + integerValue(p[7], what, modelName));
                }
            }
            else if (op == "Resize" || op == "Upsample")
            {
                const std::string& sc = n.input_size() > 2 ? n.input(2) : (op == "Upsample" && n.input_size() > 1 ? n.input(1) : std::string());
                if (!sc.empty() && isConst(sc))
                {
                    std::vector<double> f = tensorValues(*consts[sc], modelName);
                    const std::string what = "the scales of " + op + " node '" + n.name() + "'";
                    if (f.size() == 4)
                        s = std::make_pair(integerValue(std::floor(s.first * f[2]), what, modelName),
                                           integerValue(std::floor(s.second * f[3]), what, modelName));
                }
                else if (n.input_size() > 3 && isConst(n.input(3)))
                {
                    std::vector<double> f = tensorValues(*consts[n.input(3)], modelName);
                    const std::string what = "the sizes of " + op + " node '" + n.name() + "'";
                    if (f.size() == 4)
                        s = std::make_pair(integerValue(f[2], what, modelName), integerValue(f[3], what, modelName));
                }
            }
            else if (op == "Shape" || op == "Transpose" || op == "Reshape" || op == "Flatten" || op == "Slice")
                continue;  // not a plain NCHW map any more (or not one we follow)
            for (const auto& out : n.output())
                hw[out] = s;
        }
        return hw;
    }

    // Resize(X, roi, _, sizes = Concat(Slice(Shape(X), 0, 2), hw)) -> Resize(X, roi, scales).
    void resizeSizesToScales()
    {
        for (int i = 0; i < graph.node_size(); i++)
        {
            onnx::NodeProto& n = *graph.mutable_node(i);
            if (n.op_type() != "Resize" || n.input_size() < 4 || n.input(3).empty() || isConst(n.input(3)))
                continue;
            const onnx::NodeProto* concat = producer(graph, n.input(3));
            if (!concat || concat->op_type() != "Concat" || concat->input_size() != 2 || !isConst(concat->input(1)))
                fail(modelName, "Resize node '" + n.name() + "' computes its sizes in a way the loader does not know");
            const onnx::NodeProto* slice = producer(graph, concat->input(0));
            const onnx::NodeProto* shape = slice && slice->op_type() == "Slice" ? producer(graph, slice->input(0)) : nullptr;
            if (!shape || shape->op_type() != "Shape" || shape->input(0) != n.input(0))
                fail(modelName, "Resize node '" + n.name() + "' takes sizes that are not its input's N, C and a constant H, W");
            std::vector<double> target = tensorValues(*consts[concat->input(1)], modelName);
            auto hw = spatialSizes();
            if (target.size() != 2 || !hw.count(n.input(0)))
                fail(modelName, "cannot tell the input size of Resize node '" + n.name() + "'");
            std::pair<int64_t, int64_t> src = hw[n.input(0)];
            if (src.first <= 0 || src.second <= 0)
                fail(modelName, "Resize node '" + n.name() + "' has an empty input");
            // tf2onnx wrote absolute sizes for the input size it exported at; M-LSD's decoder
            // upsamples by whole factors, so anything else means the declared input was edited.
            const std::string what = "the sizes of Resize node '" + n.name() + "'";
            const int64_t targetH = integerValue(target[0], what, modelName), targetW = integerValue(target[1], what, modelName);
            if (targetH <= src.first || targetW <= src.second || targetH % src.first || targetW % src.second)
                fail(modelName, "Resize node '" + n.name() + "' targets " + std::to_string(targetH) + "x" + std::to_string(targetW) +
                           " from " + std::to_string(src.first) + "x" + std::to_string(src.second) +
                           ": the graph's sizes do not match its declared input size (was the input shape edited? "
                           "use Params::inputSize to run at another size)");
            std::string scalesName = n.name() + "/mlsd_scales";
            *graph.add_initializer() = makeTensor(scalesName, onnx::TensorProto::FLOAT,
                                              {1.0, 1.0, target[0] / double(src.first), target[1] / double(src.second)},
                                              modelName);
            if (n.input(1).empty() || !isConst(n.input(1)))
            {
                std::string roiName = n.name() + "/mlsd_roi";
                *graph.add_initializer() = makeTensor(roiName, onnx::TensorProto::FLOAT, {}, modelName);
                n.set_input(1, roiName);
            }
            n.set_input(2, scalesName);
            n.mutable_input()->DeleteSubrange(3, n.input_size() - 3);
            indexConstants();
        }
    }

    // Keep only the nodes the output depends on, and the initializers they read.
    void prune()
    {
        const int left = graph::prune(graph, inputName);
        indexConstants();
        if (left == 0)
            fail(modelName, "no node computes the map output");
    }

    // The variant is told by size: M-LSD-tiny has ~0.6M weights, M-LSD ~1.5M (BN folded).
    void countWeights()
    {
        int64_t total = 0;
        for (const auto& n : graph.node())
            if (n.op_type() == "Conv")
                for (int k = 1; k < n.input_size(); k++)
                    if (isConst(n.input(k)))
                        total += elementCount(*consts[n.input(k)], modelName);
        info.weightCount = total;
        info.variant = total > 1000000 ? "large" : "tiny";
    }
};

} // namespace

ModelInfo normalizeGraph(onnx::ModelProto& model, const std::string& modelName)
{
    CV_TRACE_FUNCTION();
    return Normalizer(model, modelName).run();
}

}}} // namespace cv::mlsd::detail
