// What the timing tools share: medians of timed runs, alone or two alternated, and cv::dnn's
// per-layer profile as medians.

#ifndef MLSD_TOOLS_TIMING_HPP
#define MLSD_TOOLS_TIMING_HPP

#include <opencv2/dnn.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

// The median of @p runs timed calls of @p f, after 3 warm-ups.
inline double medianMs(int runs, const std::function<void()>& f)
{
    for (int i = 0; i < 3; i++) f();
    std::vector<double> ms;
    for (int i = 0; i < runs; i++)
    {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

// Medians of @p f and @p g timed alternately, each after 3 warm-ups.
inline std::pair<double, double> alternatedMs(int runs, const std::function<void()>& f, const std::function<void()>& g)
{
    for (int i = 0; i < 3; i++) { f(); g(); }
    std::vector<double> a, b;
    for (int i = 0; i < runs; i++)
    {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        g();
        const auto t2 = std::chrono::steady_clock::now();
        a.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        b.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return std::make_pair(a[a.size() / 2], b[b.size() / 2]);
}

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
