// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

#include "../precomp.hpp"
#include "onnx_graph.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

namespace cv {
namespace mlsd {
namespace detail {
namespace graph {

[[noreturn]] void fail(const std::string& modelName, const std::string& msg)
{
    CV_Error(Error::StsBadArg, "mlsd: " + modelName + ": " + msg);
}

const onnx::AttributeProto* findAttr(const onnx::NodeProto& node, const char* name)
{
    for (const auto& a : node.attribute())
        if (a.name() == name)
            return &a;
    return nullptr;
}

std::vector<int64_t> intsAttr(const onnx::NodeProto& node, const char* name, std::vector<int64_t> def)
{
    const onnx::AttributeProto* a = findAttr(node, name);
    if (!a)
        return def;
    return std::vector<int64_t>(a->ints().begin(), a->ints().end());
}

onnx::AttributeProto intAttr(const char* name, int64_t v)
{
    onnx::AttributeProto a;
    a.set_name(name);
    a.set_type(onnx::AttributeProto::INT);
    a.set_i(v);
    return a;
}

int64_t elementCount(const onnx::TensorProto& t, const std::string& modelName)
{
    int64_t n = 1;
    for (int64_t d : t.dims())
    {
        if (d < 0 || (d > 0 && n > (int64_t(1) << 40) / d))
            fail(modelName, "tensor '" + t.name() + "' declares an invalid or huge shape");
        n *= d;
    }
    return n;
}

// Values of a numeric constant as doubles; checks that the stored data matches the declared shape.
std::vector<double> tensorValues(const onnx::TensorProto& t, const std::string& modelName)
{
    const int64_t n = elementCount(t, modelName);
    std::vector<double> v;
    const std::string& raw = t.raw_data();
    auto need = [&](size_t have, size_t elemSize) {
        if (have != size_t(n) * elemSize)
            fail(modelName, "tensor '" + t.name() + "' holds " + std::to_string(have / std::max<size_t>(elemSize, 1)) +
                           " values but declares " + std::to_string(n));
    };
    switch (t.data_type())
    {
    case onnx::TensorProto::FLOAT:
        if (t.has_raw_data()) { need(raw.size(), 4); v.resize(n); for (int64_t i = 0; i < n; i++) { float f; memcpy(&f, raw.data() + 4 * i, 4); v[i] = f; } }
        else { need(t.float_data_size(), 1); v.assign(t.float_data().begin(), t.float_data().end()); }
        break;
    case onnx::TensorProto::INT64:
        if (t.has_raw_data()) { need(raw.size(), 8); v.resize(n); for (int64_t i = 0; i < n; i++) { int64_t x; memcpy(&x, raw.data() + 8 * i, 8); v[i] = double(x); } }
        else { need(t.int64_data_size(), 1); v.assign(t.int64_data().begin(), t.int64_data().end()); }
        break;
    case onnx::TensorProto::INT32:
        if (t.has_raw_data()) { need(raw.size(), 4); v.resize(n); for (int64_t i = 0; i < n; i++) { int32_t x; memcpy(&x, raw.data() + 4 * i, 4); v[i] = x; } }
        else { need(t.int32_data_size(), 1); v.assign(t.int32_data().begin(), t.int32_data().end()); }
        break;
    default:
        fail(modelName, "constant '" + t.name() + "' has an unsupported data type " + std::to_string(t.data_type()));
    }
    return v;
}

int64_t integerValue(double v, const std::string& what, const std::string& modelName)
{
    const double limit = double(int64_t(1) << 40);
    if (!(v >= -limit && v <= limit))  // NaN fails too
        fail(modelName, what + " holds " + std::to_string(v) + ", not a usable integer");
    return int64_t(v);
}

namespace {
template <typename T> T saturatingInteger(double x, const std::string& name, const std::string& modelName)
{
    if (std::isnan(x))
        fail(modelName, "constant '" + name + "' would hold a NaN in an integer tensor");
    // int64's max() as a double rounds up to 2^63, itself out of range: hence >=.
    if (x >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    if (x <= double(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
    return T(x);
}
} // namespace

onnx::TensorProto makeTensor(const std::string& name, int dataType, const std::vector<double>& values,
                             const std::string& modelName)
{
    onnx::TensorProto t;
    t.set_name(name);
    t.set_data_type(dataType);
    t.add_dims(int64_t(values.size()));
    for (double x : values)
    {
        if (dataType == onnx::TensorProto::FLOAT) t.add_float_data(float(x));
        else if (dataType == onnx::TensorProto::INT64) t.add_int64_data(saturatingInteger<int64_t>(x, name, modelName));
        else t.add_int32_data(saturatingInteger<int32_t>(x, name, modelName));
    }
    return t;
}

std::vector<int64_t> tensorShape(const onnx::ValueInfoProto& vi)
{
    std::vector<int64_t> dims;
    if (!vi.type().has_tensor_type() || !vi.type().tensor_type().has_shape())
        return dims;
    for (const auto& d : vi.type().tensor_type().shape().dim())
        dims.push_back(d.has_dim_value() ? d.dim_value() : -1);
    return dims;
}

void setTensorShape(onnx::ValueInfoProto& vi, const std::vector<int64_t>& dims)
{
    auto* shape = vi.mutable_type()->mutable_tensor_type()->mutable_shape();
    shape->clear_dim();
    for (int64_t d : dims)
    {
        if (d >= 0) shape->add_dim()->set_dim_value(d);
        else shape->add_dim()->set_dim_param("?");
    }
}

Initializers initializers(onnx::GraphProto& graph)
{
    Initializers r;
    for (auto& t : *graph.mutable_initializer())
        r[t.name()] = &t;
    return r;
}

const onnx::NodeProto* producer(const onnx::GraphProto& graph, const std::string& tensor)
{
    for (const auto& n : graph.node())
        for (const auto& out : n.output())
            if (out == tensor) return &n;
    return nullptr;
}

std::unordered_map<std::string, int> producerIndex(const onnx::GraphProto& graph)
{
    std::unordered_map<std::string, int> r;
    for (int i = 0; i < graph.node_size(); i++)
        for (const auto& o : graph.node(i).output())
            r[o] = i;
    return r;
}

std::vector<onnx::NodeProto*> consumers(onnx::GraphProto& graph, const std::string& tensor)
{
    std::vector<onnx::NodeProto*> r;
    for (auto& n : *graph.mutable_node())
        for (const auto& in : n.input())
            if (in == tensor) { r.push_back(&n); break; }
    return r;
}

std::unordered_map<std::string, int> useCounts(const onnx::GraphProto& graph)
{
    std::unordered_map<std::string, int> uses;
    for (const auto& n : graph.node())
        for (const auto& in : n.input())
            uses[in]++;
    for (const auto& o : graph.output())
        uses[o.name()] += 2;
    return uses;
}

bool isGraphOutput(const onnx::GraphProto& graph, const std::string& tensor)
{
    for (const auto& o : graph.output())
        if (o.name() == tensor) return true;
    return false;
}

void renameInputs(onnx::GraphProto& graph, const std::string& from, const std::string& to)
{
    for (auto& n : *graph.mutable_node())
        for (auto& in : *n.mutable_input())
            if (in == from) in = to;
    for (auto& out : *graph.mutable_output())
        if (out.name() == from) out.set_name(to);
}

void deleteNodes(onnx::GraphProto& graph, std::vector<int> indices)
{
    std::sort(indices.begin(), indices.end());
    for (int j = int(indices.size()) - 1; j >= 0; j--)
        graph.mutable_node()->DeleteSubrange(indices[j], 1);
}

int prune(onnx::GraphProto& graph, const std::string& imageInput)
{
    std::unordered_set<std::string> live;
    for (const auto& o : graph.output()) live.insert(o.name());
    std::vector<bool> keep(graph.node_size(), false);
    for (int i = graph.node_size() - 1; i >= 0; i--)
    {
        const onnx::NodeProto& n = graph.node(i);
        bool needed = false;
        for (const auto& out : n.output()) needed = needed || live.count(out);
        if (!needed) continue;
        keep[i] = true;
        for (const auto& in : n.input()) live.insert(in);
    }
    google::protobuf::RepeatedPtrField<onnx::NodeProto> kept;
    for (int i = 0; i < graph.node_size(); i++)
        if (keep[i]) kept.Add()->Swap(graph.mutable_node(i));
    graph.mutable_node()->Swap(&kept);

    google::protobuf::RepeatedPtrField<onnx::TensorProto> inits;
    for (auto& t : *graph.mutable_initializer())
        if (live.count(t.name())) inits.Add()->Swap(&t);
    graph.mutable_initializer()->Swap(&inits);
    // Initializers listed as graph inputs (older exporters) go with them.
    google::protobuf::RepeatedPtrField<onnx::ValueInfoProto> ins;
    for (auto& in : *graph.mutable_input())
        if (in.name() == imageInput || live.count(in.name())) ins.Add()->Swap(&in);
    graph.mutable_input()->Swap(&ins);
    return graph.node_size();
}


std::string imageInput(const onnx::GraphProto& graph)
{
    std::unordered_set<std::string> inits;
    for (const auto& t : graph.initializer())
        inits.insert(t.name());
    std::string name;
    int count = 0;
    for (const auto& in : graph.input())
        if (!inits.count(in.name())) { name = in.name(); count++; }
    return count == 1 ? name : std::string();
}

}}}} // namespace cv::mlsd::detail::graph
