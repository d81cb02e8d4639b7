// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The ONNX graph helpers every rewrite uses (graph/importer_rewrites.cpp, graph/speed_rewrites.cpp):
// attributes, constants, and the wiring of nodes (who produces a tensor, who reads it). Inside
// the module only; nothing here is part of the stages' interface (mlsd_stages.hpp).

#ifndef OPENCV_MLSD_GRAPH_ONNX_GRAPH_HPP
#define OPENCV_MLSD_GRAPH_ONNX_GRAPH_HPP

#include <onnx/onnx_pb.h>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace cv {
namespace mlsd {
namespace detail {
namespace graph {

//! cv::Exception (StsBadArg) "mlsd: <modelName>: <msg>": every rewrite refuses a graph this way.
[[noreturn]] void fail(const std::string& modelName, const std::string& msg);

//! A node's attribute by name, nullptr when absent.
const onnx::AttributeProto* findAttr(const onnx::NodeProto& node, const char* name);
//! An INTS attribute's values, @p def when absent.
std::vector<int64_t> intsAttr(const onnx::NodeProto& node, const char* name, std::vector<int64_t> def);
//! A new INT attribute.
onnx::AttributeProto intAttr(const char* name, int64_t v);

//! Number of elements a tensor declares; fails on negative or huge shapes.
int64_t elementCount(const onnx::TensorProto& t, const std::string& modelName);
//! Values of a numeric constant (float32, int64, int32) as doubles; checks that the stored data
//! matches the declared shape.
std::vector<double> tensorValues(const onnx::TensorProto& t, const std::string& modelName);
//! A constant's value used as a size, pad or index: fails, naming @p what, when it is not finite or
//! beyond +-2^40 (no M-LSD graph comes near; a cast of such a double to an integer is undefined).
int64_t integerValue(double v, const std::string& what, const std::string& modelName);
//! A 1-D constant of @p dataType holding @p values. Integer types saturate (INT64_MAX, Slice's
//! "to the end", comes back as 2^63 from a double); a NaN for an integer type fails.
onnx::TensorProto makeTensor(const std::string& name, int dataType, const std::vector<double>& values,
                             const std::string& modelName);
//! A value's declared dimensions, -1 for symbolic ones; empty when it declares no shape.
std::vector<int64_t> tensorShape(const onnx::ValueInfoProto& vi);
void setTensorShape(onnx::ValueInfoProto& vi, const std::vector<int64_t>& dims);

//! Initializers by name (pointers into @p graph: rebuild after adding or removing initializers).
typedef std::unordered_map<std::string, onnx::TensorProto*> Initializers;
Initializers initializers(onnx::GraphProto& graph);

//! The node that produces @p tensor, nullptr for graph inputs and constants.
const onnx::NodeProto* producer(const onnx::GraphProto& graph, const std::string& tensor);
//! Index of the node producing each tensor (a snapshot: rebuild after editing nodes).
std::unordered_map<std::string, int> producerIndex(const onnx::GraphProto& graph);
//! The nodes that read @p tensor, in graph order.
std::vector<onnx::NodeProto*> consumers(onnx::GraphProto& graph, const std::string& tensor);
//! How often each tensor is read by a node; a graph output counts 2 more, so that a rewrite
//! asking "read once?" never fuses an output away (a snapshot, as producerIndex).
std::unordered_map<std::string, int> useCounts(const onnx::GraphProto& graph);
bool isGraphOutput(const onnx::GraphProto& graph, const std::string& tensor);

//! Every read of @p from (node inputs and graph outputs) becomes a read of @p to.
void renameInputs(onnx::GraphProto& graph, const std::string& from, const std::string& to);
//! Removes the nodes at @p indices (any order, no duplicates).
void deleteNodes(onnx::GraphProto& graph, std::vector<int> indices);
//! Keeps only the nodes the graph outputs depend on, the initializers they read and the graph
//! inputs among those (and @p imageInput); returns the number of nodes left.
int prune(onnx::GraphProto& graph, const std::string& imageInput);
//! The graph's one input that is not an initializer ("" when there is none or several).
std::string imageInput(const onnx::GraphProto& graph);

}}}} // namespace cv::mlsd::detail::graph

#endif
