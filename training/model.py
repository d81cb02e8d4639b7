"""M-LSD and M-LSD-tiny (Gu et al., AAAI 2022) as PyTorch modules.

Encoder: MobileNetV2 (Sandler et al., CVPR 2018) inverted-residual blocks, cut after the 64-channel
stage (tiny, output stride 16) or the 96-channel stage (large, output stride 16). Decoder: top-down
blocks A (1x1 conv of the skip and of the deeper map, concatenated), B (3x3 conv with a residual,
then a 3x3 conv), C (dilated 3x3, 3x3, 1x1 to 16 maps). Output: 16 maps at half the input size,
in the official models' channel order (TP centre at 7, TP displacements 8..11).

Layer for layer this follows the released TFLite models (read from their ONNX export): stride-2
convolutions pad bottom/right only (TensorFlow's SAME), activations are ReLU6 in the encoder and
ReLU in the decoder, upsampling is bilinear (half-pixel centres). Each convolution is followed by a
BatchNorm, as in training; the released weights have BN folded into the convolution, and
load_official_onnx() loads them with the BN set to identity.
"""
import torch
import torch.nn as nn
import torch.nn.functional as F

# Inverted-residual stages (expansion t, channels c, blocks n, stride s) after the stem and the
# first (t = 1) block, as MobileNetV2; tiny stops after the 64-channel stage.
STAGES = {"tiny": [(6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2)],
          "large": [(6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2), (6, 96, 3, 1)]}


class ConvBN(nn.Sequential):
    """Conv (+ bias) + BatchNorm + activation; stride 2 pads bottom/right as TensorFlow's SAME."""

    def __init__(self, cin, cout, k=1, stride=1, groups=1, dilation=1, act="relu6"):
        self.same_pad = stride == 2
        pad = 0 if self.same_pad else dilation * (k // 2)
        layers = [nn.Conv2d(cin, cout, k, stride, pad, dilation=dilation, groups=groups, bias=True),
                  nn.BatchNorm2d(cout)]
        if act == "relu6":
            layers.append(nn.ReLU6(inplace=True))
        elif act == "relu":
            layers.append(nn.ReLU(inplace=True))
        super().__init__(*layers)

    def forward(self, x):
        if self.same_pad:
            x = F.pad(x, (0, 1, 0, 1))
        return super().forward(x)


class InvertedResidual(nn.Module):
    def __init__(self, cin, cout, stride, expand):
        super().__init__()
        hidden = cin * expand
        layers = []
        if expand != 1:
            layers.append(ConvBN(cin, hidden, 1))
        layers += [ConvBN(hidden, hidden, 3, stride, groups=hidden), ConvBN(hidden, cout, 1, act=None)]
        self.block = nn.Sequential(*layers)
        self.residual = stride == 1 and cin == cout

    def forward(self, x):
        y = self.block(x)
        return x + y if self.residual else y


class BlockA(nn.Module):
    """Top-down fusion: 1x1 conv + ReLU of the deeper map and of the skip, concatenated [skip, deep]."""

    def __init__(self, c_deep, c_skip, c_out):
        super().__init__()
        self.deep = ConvBN(c_deep, c_out, 1, act="relu")
        self.skip = ConvBN(c_skip, c_out, 1, act="relu")

    def forward(self, deep, skip):
        d = self.deep(deep)
        return torch.cat([self.skip(skip), d], 1)


class BlockB(nn.Module):
    """3x3 conv + ReLU with a residual around it, then a 3x3 conv + ReLU."""

    def __init__(self, c_in, c_out):
        super().__init__()
        self.conv1 = ConvBN(c_in, c_in, 3, act="relu")
        self.conv2 = ConvBN(c_in, c_out, 3, act="relu")

    def forward(self, x):
        return self.conv2(self.conv1(x) + x)


class BlockC(nn.Module):
    """Dilated 3x3 (rate 5), 3x3, then 1x1 to the 16 output maps (no activation)."""

    def __init__(self, c_in, c_mid=64, c_out=16):
        super().__init__()
        self.conv1 = ConvBN(c_in, c_mid, 3, dilation=5, act="relu")
        self.conv2 = ConvBN(c_mid, c_mid, 3, act="relu")
        self.out = nn.Conv2d(c_mid, c_out, 1)

    def forward(self, x):
        return self.out(self.conv2(self.conv1(x)))


def up2(x):
    return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)


class MLSD(nn.Module):
    """M-LSD (variant "large") or M-LSD-tiny (variant "tiny"). Input [N, 4, S, S] (RGB + a ones
    channel, 0..255, as the official models) or [N, 3, S, S] with in_channels=3."""

    def __init__(self, variant="tiny", in_channels=4):
        super().__init__()
        if variant not in STAGES:
            raise ValueError("variant must be 'tiny' or 'large'")
        self.variant = variant
        self.stem = ConvBN(in_channels, 32, 3, 2)
        blocks = [InvertedResidual(32, 16, 1, 1)]
        cin = 16
        for t, c, n, s in STAGES[variant]:
            for i in range(n):
                blocks.append(InvertedResidual(cin, c, s if i == 0 else 1, t))
                cin = c
        self.blocks = nn.ModuleList(blocks)
        if variant == "tiny":
            # skips: block 2 (S/4, 24), block 5 (S/8, 32); deepest: block 9 (S/16, 64).
            self.a1, self.b1 = BlockA(64, 32, 64), BlockB(128, 64)
            self.a2, self.b2 = BlockA(64, 24, 32), BlockB(64, 64)
            self.c = BlockC(64)
        else:
            # skips: block 0 (S/2, 16), 2 (S/4, 24), 5 (S/8, 32), 9 (S/16, 64); deepest: block 12 (S/16, 96).
            self.a1, self.b1 = BlockA(96, 64, 64), BlockB(128, 64)
            self.a2, self.b2 = BlockA(64, 32, 64), BlockB(128, 64)
            self.a3, self.b3 = BlockA(64, 24, 64), BlockB(128, 64)
            self.a4, self.b4 = BlockA(64, 16, 64), BlockB(128, 64)
            self.c = BlockC(64)

    def forward(self, x):
        x = x * (1.0 / 127.5) - 1.0  # as the official graph: 0..255 -> -1..1
        x = self.stem(x)
        feats = []
        for b in self.blocks:
            x = b(x)
            feats.append(x)
        if self.variant == "tiny":
            y = self.b1(self.a1(up2(feats[9]), feats[5]))
            y = self.b2(self.a2(up2(y), feats[2]))
            return up2(self.c(y))
        y = self.b1(self.a1(feats[12], feats[9]))
        y = self.b2(self.a2(up2(y), feats[5]))
        y = self.b3(self.a3(up2(y), feats[2]))
        y = self.b4(self.a4(up2(y), feats[0]))
        return self.c(y)


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())


def folded_weight_count(model):
    """Weights and biases of the convolutions only (what the BN-folded official ONNX holds)."""
    return sum(m.weight.numel() + m.bias.numel() for m in model.modules() if isinstance(m, nn.Conv2d))
