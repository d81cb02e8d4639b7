"""The released M-LSD weights (ONNX, BN folded into the convolutions) into training.model.MLSD.

The ONNX convolutions are taken in graph order and the PyTorch ones in execution order; each is
matched to the next unused one of the same kind (weight shape, stride, dilation, groups). Both
orders are topological, and convolutions of one kind follow each other in the same order in both
(checked: a shape or count mismatch raises), so this needs no names. BatchNorm layers are set to
the identity, so the network computes exactly the folded model.
"""
import onnx
import torch
import torch.nn as nn
from onnx import helper, numpy_helper

from .model import MLSD


def _onnx_convs(graph):
    inits = {i.name: numpy_helper.to_array(i) for i in graph.initializer}
    convs = []
    for n in graph.node:
        if n.op_type != "Conv":
            continue
        a = {x.name: helper.get_attribute_value(x) for x in n.attribute}
        w = inits[n.input[1]]
        b = inits[n.input[2]] if len(n.input) > 2 else None
        convs.append(dict(w=w, b=b, stride=tuple(a.get("strides", [1, 1])), dilation=tuple(a.get("dilations", [1, 1])),
                          groups=a.get("group", 1), name=n.name))
    return convs


def _torch_convs_in_execution_order(model, in_channels, size=64):
    order = []
    hooks = [m.register_forward_hook(lambda mod, i, o: order.append(mod))
             for m in model.modules() if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        model(torch.zeros(1, in_channels, size, size))
    for h in hooks:
        h.remove()
    return order


def variant_of(graph):
    """'large' when the graph holds the 96-channel stage (a 384 -> 96 projection), else 'tiny'."""
    return "large" if any(c["w"].shape[:2] == (96, 384) for c in _onnx_convs(graph)) else "tiny"


def input_size_of(graph):
    dims = [d.dim_value for d in graph.input[0].type.tensor_type.shape.dim]
    return dims[1] if dims[3] in (3, 4) else dims[2]  # NHWC (official) or NCHW


def load_official_onnx(path, model=None):
    """Returns (model, input size) with the weights of the official ONNX file at path."""
    m = onnx.load(path)
    convs = _onnx_convs(m.graph)
    if model is None:
        model = MLSD(variant_of(m.graph), in_channels=convs[0]["w"].shape[1])
    model.eval()
    targets = _torch_convs_in_execution_order(model, convs[0]["w"].shape[1])
    if len(targets) != len(convs):
        raise ValueError("the ONNX graph has %d convolutions, the %s network %d" % (len(convs), model.variant, len(targets)))
    used = [False] * len(convs)
    with torch.no_grad():
        for t in targets:
            kind = (tuple(t.weight.shape), t.stride, t.dilation, t.groups)
            j = next((k for k, c in enumerate(convs) if not used[k] and
                      (c["w"].shape, c["stride"], c["dilation"], c["groups"]) == kind), None)
            if j is None:
                raise ValueError("no ONNX convolution left for a PyTorch one of kind %s" % (kind,))
            used[j] = True
            t.weight.copy_(torch.from_numpy(convs[j]["w"].copy()))
            t.bias.copy_(torch.from_numpy(convs[j]["b"].copy()) if convs[j]["b"] is not None else torch.zeros_like(t.bias))
        for bn in model.modules():
            if isinstance(bn, nn.BatchNorm2d):
                bn.weight.fill_(1.0)
                bn.bias.zero_()
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)  # (x - 0) / sqrt(var + eps) = x
    return model, input_size_of(m.graph)
