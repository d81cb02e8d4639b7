// What the timing tools share: cv::dnn's per-layer profile as medians.

#ifndef MLSD_NET_PROFILE_HPP
#define MLSD_NET_PROFILE_HPP

#include <opencv2/dnn.hpp>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

// Per-layer medians of cv::dnn's profile over @p runs forward passes: (layer name, ms), in the
// net's order.
inline std::vector<std::pair<std::string, double> > layerMedians(cv::dnn::Net& net, const cv::Mat& blob,
                                                                 const std::string& output, int runs)
{
    const std::vector<cv::String> names = net.getLayerNames();
    std::vector<std::vector<double> > t(names.size());
    for (int r = 0; r < runs; r++)
    {
        net.setInput(blob);
        net.forward(output);
        std::vector<double> ticks;
        net.getPerfProfile(ticks);
        for (size_t i = 0; i < ticks.size() && i < t.size(); i++)
            t[i].push_back(ticks[i] * 1000.0 / cv::getTickFrequency());
    }
    std::vector<std::pair<std::string, double> > med;
    for (size_t i = 0; i < names.size(); i++)
    {
        std::sort(t[i].begin(), t[i].end());
        med.push_back(std::make_pair(names[i], t[i].empty() ? 0.0 : t[i][t[i].size() / 2]));
    }
    return med;
}

#endif
