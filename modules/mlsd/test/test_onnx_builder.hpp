// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// Small ONNX graphs built in the tests (one builder for every test file that needs one).

#ifndef OPENCV_MLSD_TEST_ONNX_BUILDER_HPP
#define OPENCV_MLSD_TEST_ONNX_BUILDER_HPP

#include "test_precomp.hpp"

#include <onnx/onnx_pb.h>

#include <string>
#include <vector>

namespace opencv_test {
namespace onnx_builder {

//! An empty model (IR 7, opset 11, as the released files) whose graph is named @p name.
inline onnx::ModelProto model(const std::string& name)
{
    onnx::ModelProto m;
    m.set_ir_version(7);
    m.add_opset_import()->set_version(11);
    m.mutable_graph()->set_name(name);
    return m;
}

//! A float tensor value of fixed shape (a graph input or output).
inline void addValue(onnx::ValueInfoProto* vi, const std::string& name, const std::vector<int64_t>& dims)
{
    vi->set_name(name);
    auto* t = vi->mutable_type()->mutable_tensor_type();
    t->set_elem_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->mutable_shape()->add_dim()->set_dim_value(d);
}

//! A float initializer of shape @p dims, uniform in [-scale, scale).
inline void addFloatTensor(onnx::GraphProto* g, const std::string& name, const std::vector<int64_t>& dims, RNG& rng,
                           float scale)
{
    onnx::TensorProto* t = g->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    int64_t n = 1;
    for (int64_t d : dims) { t->add_dims(d); n *= d; }
    for (int64_t i = 0; i < n; i++) t->add_float_data(rng.uniform(-scale, scale));
}

//! A node of type @p op reading @p inputs and writing @p outputs.
inline onnx::NodeProto* addNode(onnx::GraphProto* g, const std::string& op, const std::string& name,
                                const std::vector<std::string>& inputs, const std::vector<std::string>& outputs)
{
    onnx::NodeProto* n = g->add_node();
    n->set_op_type(op);
    n->set_name(name);
    for (const std::string& in : inputs) n->add_input(in);
    for (const std::string& out : outputs) n->add_output(out);
    return n;
}

inline void addInts(onnx::NodeProto* n, const char* name, const std::vector<int64_t>& v)
{
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t x : v) a->add_ints(x);
}

inline void addInt(onnx::NodeProto* n, const char* name, int64_t v)
{
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(v);
}

inline void addFloat(onnx::NodeProto* n, const char* name, float v)
{
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::FLOAT);
    a->set_f(v);
}

inline void addString(onnx::NodeProto* n, const char* name, const std::string& v)
{
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::STRING);
    a->set_s(v);
}

//! The model's bytes, as a file would hold them.
inline std::string serialize(const onnx::ModelProto& m)
{
    std::string s;
    m.SerializeToString(&s);
    return s;
}

}} // namespace opencv_test::onnx_builder

#endif
