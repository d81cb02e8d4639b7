"""M-LSD training, in PyTorch: networks, official weights, export to ONNX for the C++ module."""
