// mlsd_eval: structural AP (L-CNN's sAP^5/10/15) and a pixel F-score of a line detector on a
// dataset in L-CNN's valid.json form.
//
//   mlsd_eval --gt valid.json --images DIR
//             (--model M.onnx [--preset default|official|eval] [--topk K] [--score S] [--length-map L] [--clip]
//              | --predictions P.json | --method lsd|fld)
//             [--predictions-out P.json]
//   mlsd_eval --repeatability --images DIR ...   (repeatability.hpp: Rep and Loc under random homographies)
//
// Progress goes to stderr. Stdout ends with
//   operating point (sAP10 rule): P <v> R <v> F <v>
//   near duplicates: <n> of <m> (<v>%)
//   FH-tol: <v>
//   sAP5: <v> sAP10: <v> sAP15: <v>
// (percent, one decimal). Exit 0 on success; non-zero and a one-line message on bad input.

#include <opencv2/mlsd.hpp>
#include "app_utils.hpp"
#include "repeatability.hpp"
#include <opencv2/mlsd/evaluation.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#ifdef MLSD_WITH_XIMGPROC
#include <opencv2/ximgproc/fast_line_detector.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

namespace {

using app::die;
using app::jsonString;

// The flags (cv::CommandLineParser keys; app::CommandLine also takes "--key value"). Help text
// holds no '|', '{' or '}': the parser splits on them.
const char* kKeys =
    "{help h          | false   | print this help }"
    "{gt              |         | ground truth, L-CNN's valid.json: an array of objects with filename, width, height and lines as [[x1,y1,x2,y2],...]; required, but with --repeatability (there: the images it names, in its order) }"
    "{images          |         | folder holding the images named in the ground truth (with --model and --method) }"
    "{model           |         | evaluate an M-LSD model through cv::mlsd::LineSegmentDetector }"
    "{preset          | default | default (the detector's defaults: the official segments, validated, merged, clipped), official (or display: Params::official(), the official pipeline's display settings: top-K 200, score > 0.10, length > 20 map px) or eval (Params::forEvaluation(): top-K 1000, score > 0, no length threshold: the settings that reproduce the paper's sAP) }"
    "{topk            |         | override the preset's top-K }"
    "{score           |         | override the preset's score threshold }"
    "{length-map      |         | override the preset's length threshold, in output-map px as mlsd_detect }"
    "{clip            |         | on or off: clip segments to the image (Params::clipToImage; default: the preset's) }"
    "{validate        |         | on or off: validation against the image (Params::validateSegments; default: the preset's) }"
    "{fit             |         | on or off: move segments onto the edges their pixels fit (Params::fitToImage; default: the preset's) }"
    "{refine-image    |         | on or off: refine segments in the image itself (Params::refineInImage and orientByGradient; default: the preset's; also with --repeatability) }"
    "{validation-angle |        | Params::validationAngle (degrees) }"
    "{nfa             |         | Params::nfaThreshold }"
    "{merge           |         | merging of near duplicates at D network-input px (Params::mergeDistance, 0: off; default: the preset's) }"
    "{merge-angle     |         | Params::mergeAngle (degrees) }"
    "{merge-overlap   |         | Params::mergeOverlap }"
    "{refine          | false   | average end points over the centre's 3x3 neighbours (Params::refineEndpoints) }"
    "{aspect          | false   | run at the image's aspect ratio (Params::keepAspectRatio) }"
    "{size            | 0       | run the network at S x S instead of the model's size (Params::inputSize) }"
    "{precision       | fp32    | fp32, int16, bf16 or int8 (Params::precision) }"
    "{predictions     |         | evaluate saved predictions: an array of objects with filename, lines and scores }"
    "{method          |         | lsd: cv::createLineSegmentDetector (ranked by NFA, LSD_REFINE_ADV); fld: cv::ximgproc::createFastLineDetector (ranked by length) }"
    "{predictions-out |         | save the predictions evaluated, in the --predictions form }";

const char* kAbout =
    "mlsd_eval: structural AP (L-CNN's sAP^5/10/15) and FH-tol of a line detector on a dataset in L-CNN's\n"
    "valid.json form: one of --model, --predictions, --method (--repeatability: repeatability and\n"
    "localisation under random homographies instead, no ground truth). Besides sAP and FH-tol it prints the\n"
    "operating point (precision, recall and F of all predictions at the sAP^10 match rule, no score sweep)\n"
    "and the near-duplicate rate (cv::mlsd::countNearDuplicates: 3 degrees, 2 image px, 50% overlap).\n"
    "Flags take --key value or --key=value.";

// "on" / "off" (also 1 / 0) for a flag's value.
bool onOff(const std::string& v, const std::string& flag)
{
    if (v == "on" || v == "1") return true;
    if (v == "off" || v == "0") return false;
    die(flag + " takes on or off, got '" + v + "'", 2);
    return false;
}

// cv::FileStorage reads JSON whose top level is an object; these files are arrays, so the text
// is wrapped in {"root": ...} and read from memory.
cv::FileStorage openJsonArray(const std::string& path, const char* description)
{
    std::ifstream f(path, std::ios::binary);
    if (!f)
        die(std::string("cannot open ") + description + " '" + path + "'");
    std::stringstream ss;
    ss << f.rdbuf();
    cv::FileStorage fs;
    try
    {
        fs.open("{\"root\": " + ss.str() + "\n}", cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON);
    }
    catch (const cv::Exception&)
    {
    }
    if (!fs.isOpened() || !fs["root"].isSeq())
        die(std::string(description) + " '" + path + "' is not a JSON array");
    return fs;
}

std::vector<cv::Vec4f> readLines(const cv::FileNode& n, const std::string& where)
{
    std::vector<cv::Vec4f> r;
    if (n.empty())
        return r;
    if (!n.isSeq())
        die(where + ": \"lines\" is not an array");
    for (cv::FileNodeIterator it = n.begin(); it != n.end(); ++it)
    {
        const cv::FileNode l = *it;
        if (!l.isSeq() || l.size() != 4)
            die(where + ": a line is not [x1, y1, x2, y2]");
        r.push_back(cv::Vec4f(float(l[0]), float(l[1]), float(l[2]), float(l[3])));
    }
    return r;
}

struct Entry
{
    std::string filename;
    cv::Size size;
    std::vector<cv::Vec4f> gt, pred;
    std::vector<float> scores;
};

} // namespace

int main(int argc, char** argv)
{
    app::toolName() = "mlsd_eval";
    const app::CommandLine cl(argc, argv, std::string(kKeys) + repeatability::kKeys, kAbout);
    if (cl.has("repeatability"))
        return repeatability::run(cl);
    repeatability::refuseOutsideMode(cl);
    const std::string gtPath = cl.text("gt"), imagesDir = cl.text("images"), model = cl.text("model"),
                      predictionsIn = cl.text("predictions"), predictionsOut = cl.text("predictions-out"),
                      method = cl.text("method"), preset = cl.text("preset"), precision = cl.text("precision"),
                      clip = cl.text("clip"), validate = cl.text("validate"), fit = cl.text("fit"),
                      refineImage = cl.text("refine-image");
    const bool refine = cl.has("refine"), aspect = cl.has("aspect"), nfaGiven = cl.has("nfa");
    const int size = int(cl.number("size"));
    // -1: the preset's value.
    auto numberOr = [&cl](const char* key) { return cl.has(key) ? cl.number(key) : -1.0; };
    const double topk = numberOr("topk"), score = numberOr("score"), length = numberOr("length-map"),
                 merge = numberOr("merge"), mergeAngle = numberOr("merge-angle"), mergeOverlap = numberOr("merge-overlap"),
                 validationAngle = numberOr("validation-angle"), nfa = nfaGiven ? cl.number("nfa") : 0;
    if (gtPath.empty())
        die("--gt is required (see --help)", 2);
    if (int(!model.empty()) + int(!predictionsIn.empty()) + int(!method.empty()) != 1)
        die("give exactly one of --model, --predictions, --method (see --help)", 2);
    if ((!model.empty() || !method.empty()) && imagesDir.empty())
        die("--images is required with --model and --method", 2);
    if (preset != "default" && preset != "official" && preset != "display" && preset != "eval")
        die("--preset must be default, official (display) or eval", 2);
    const int precisionValue = app::precisionNamed(precision);
    if (!method.empty() && method != "lsd" && method != "fld")
        die("--method must be lsd or fld", 2);
#ifndef MLSD_WITH_XIMGPROC
    if (method == "fld")
        die("--method fld needs OpenCV's ximgproc module, which this build lacks");
#endif

    try
    {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        std::vector<Entry> entries;
        {
            cv::FileStorage fs = openJsonArray(gtPath, "ground truth");
            cv::FileNode root = fs["root"];
            for (cv::FileNodeIterator it = root.begin(); it != root.end(); ++it)
            {
                Entry e;
                e.filename = (std::string)(*it)["filename"];
                e.size = cv::Size(int((*it)["width"]), int((*it)["height"]));
                if (e.filename.empty() || e.size.width <= 0 || e.size.height <= 0)
                    die("ground truth entry " + std::to_string(entries.size()) + " lacks filename, width or height");
                e.gt = readLines((*it)["lines"], e.filename);
                entries.push_back(e);
            }
        }
        if (entries.empty())
            die("the ground truth holds no image");

        if (!predictionsIn.empty())
        {
            cv::FileStorage fs = openJsonArray(predictionsIn, "predictions");
            std::map<std::string, size_t> index;
            for (size_t i = 0; i < entries.size(); i++) index[entries[i].filename] = i;
            cv::FileNode root = fs["root"];
            for (cv::FileNodeIterator it = root.begin(); it != root.end(); ++it)
            {
                const std::string name = (std::string)(*it)["filename"];
                if (!index.count(name))
                    die("predictions name '" + name + "', which the ground truth lacks");
                Entry& e = entries[index[name]];
                e.pred = readLines((*it)["lines"], name);
                cv::FileNode s = (*it)["scores"];
                for (cv::FileNodeIterator si = s.begin(); si != s.end(); ++si) e.scores.push_back(float(*si));
                if (e.scores.size() != e.pred.size())
                    die("predictions for '" + name + "' have " + std::to_string(e.pred.size()) + " lines but " +
                        std::to_string(e.scores.size()) + " scores");
            }
        }
        else
        {
            cv::Ptr<cv::mlsd::LineSegmentDetector> mlsd;
            cv::Ptr<cv::LineSegmentDetector> lsd;
#ifdef MLSD_WITH_XIMGPROC
            cv::Ptr<cv::ximgproc::FastLineDetector> fld;
#endif
            if (!model.empty())
            {
                typedef cv::mlsd::LineSegmentDetector::Params Params;
                Params p = preset == "eval" ? Params::forEvaluation() : preset == "default" ? Params() : Params::official();
                if (topk >= 0) p.topK = int(topk);
                if (score >= 0) p.scoreThreshold = float(score);
                if (length >= 0) p.lengthThreshold = float(2.0 * length);
                if (!clip.empty()) p.clipToImage = onOff(clip, "--clip");
                if (!validate.empty()) p.validateSegments = onOff(validate, "--validate");
                if (!fit.empty()) p.fitToImage = onOff(fit, "--fit");
                if (!refineImage.empty()) p.refineInImage = p.orientByGradient = onOff(refineImage, "--refine-image");
                if (validationAngle >= 0) p.validationAngle = float(validationAngle);
                if (nfaGiven) p.nfaThreshold = float(nfa);
                if (merge >= 0) p.mergeDistance = float(merge);
                if (mergeAngle >= 0) p.mergeAngle = float(mergeAngle);
                if (mergeOverlap >= 0) p.mergeOverlap = float(mergeOverlap);
                p.refineEndpoints = refine;
                p.keepAspectRatio = aspect;
                if (size > 0) p.inputSize = cv::Size(size, size);
                p.precision = precisionValue;
                mlsd = cv::mlsd::createLineSegmentDetector(model, p);
            }
            else if (method == "lsd")
                lsd = cv::createLineSegmentDetector(cv::LSD_REFINE_ADV);
#ifdef MLSD_WITH_XIMGPROC
            else
                fld = cv::ximgproc::createFastLineDetector();
#endif
            const bool tty = isatty(fileno(stderr)) != 0;
            float maxKey = 0;
            for (size_t i = 0; i < entries.size(); i++)
            {
                Entry& e = entries[i];
                const std::string path = imagesDir + "/" + e.filename;
                cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
                if (img.empty())
                    die("cannot read image '" + path + "'");
                if (img.size() != e.size)
                    die("image '" + path + "' is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                        ", the ground truth says " + std::to_string(e.size.width) + "x" + std::to_string(e.size.height));
                if (mlsd)
                    mlsd->detectWithScores(img, e.pred, e.scores);
                else
                {
                    cv::Mat gray, nfa;
                    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
                    if (lsd)
                    {
                        lsd->detect(gray, e.pred, cv::noArray(), cv::noArray(), nfa);
                        e.scores.assign(nfa.begin<double>(), nfa.end<double>());
                    }
#ifdef MLSD_WITH_XIMGPROC
                    else
                    {
                        fld->detect(gray, e.pred);
                        for (const cv::Vec4f& s : e.pred) e.scores.push_back(std::hypot(s[2] - s[0], s[3] - s[1]));
                    }
#endif
                    // Best first, as the matching takes them.
                    std::vector<size_t> order(e.pred.size());
                    for (size_t k = 0; k < order.size(); k++) order[k] = k;
                    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return e.scores[a] > e.scores[b]; });
                    std::vector<cv::Vec4f> pl; std::vector<float> ps;
                    for (size_t k : order) { pl.push_back(e.pred[k]); ps.push_back(e.scores[k]); maxKey = std::max(maxKey, e.scores[k]); }
                    e.pred.swap(pl); e.scores.swap(ps);
                }
                if (tty)
                    std::fprintf(stderr, "\rmlsd_eval: %zu/%zu %s", i + 1, entries.size(), e.filename.c_str());
                else if ((i + 1) % 10 == 0 || i + 1 == entries.size())
                    std::fprintf(stderr, "mlsd_eval: %zu/%zu images\n", i + 1, entries.size());
            }
            if (tty)
                std::fprintf(stderr, "\n");
            // The pixel F-score sweeps thresholds in [0, 1]: classical rankings are scaled into it.
            if (!method.empty() && maxKey > 0)
                for (Entry& e : entries)
                    for (float& s : e.scores) s /= maxKey;
        }

        if (!predictionsOut.empty())
        {
            std::ofstream f(predictionsOut);
            if (!f) die("cannot write '" + predictionsOut + "'");
            f << "[";
            char buf[128];
            for (size_t i = 0; i < entries.size(); i++)
            {
                const Entry& e = entries[i];
                f << (i ? ",\n " : "") << "{\"filename\": " << jsonString(e.filename) << ", \"lines\": [";
                for (size_t k = 0; k < e.pred.size(); k++)
                {
                    std::snprintf(buf, sizeof(buf), "%s[%.4f, %.4f, %.4f, %.4f]", k ? ", " : "", e.pred[k][0], e.pred[k][1], e.pred[k][2], e.pred[k][3]);
                    f << buf;
                }
                f << "], \"scores\": [";
                for (size_t k = 0; k < e.scores.size(); k++)
                {
                    std::snprintf(buf, sizeof(buf), "%s%.7g", k ? ", " : "", e.scores[k]);
                    f << buf;
                }
                f << "]}";
            }
            f << "]\n";
            if (!f) die("writing '" + predictionsOut + "' failed");
        }

        cv::mlsd::StructuralAP sap;
        cv::mlsd::PixelFScore fh;
        size_t predCount = 0, gtCount = 0, duplicates = 0;
        for (const Entry& e : entries)
        {
            sap.add(e.pred, e.scores, e.gt, e.size);
            fh.add(e.pred, e.scores, e.gt, e.size);
            predCount += e.pred.size();
            gtCount += e.gt.size();
            duplicates += size_t(cv::mlsd::countNearDuplicates(e.pred));
        }
        std::vector<double> prec, rec;
        sap.operatingPoint(prec, rec);
        const double f10 = prec[1] + rec[1] > 0 ? 2 * prec[1] * rec[1] / (prec[1] + rec[1]) : 0.0;
        const std::vector<double> ap = sap.compute();
        float bestT = 0;
        const double f = fh.compute(&bestT);
        std::fprintf(stderr, "mlsd_eval: %zu images, %zu predictions, %zu ground-truth segments\n", entries.size(), predCount, gtCount);
        std::printf("operating point (sAP10 rule): P %.1f R %.1f F %.1f\n", 100.0 * prec[1], 100.0 * rec[1], 100.0 * f10);
        std::printf("near duplicates: %zu of %zu (%.1f%%)\n", duplicates, predCount,
                    100.0 * double(duplicates) / double(std::max<size_t>(predCount, 1)));
        std::printf("FH-tol: %.1f (at score >= %.2f)\n", 100.0 * f, bestT);
        std::printf("sAP5: %.1f sAP10: %.1f sAP15: %.1f\n", 100.0 * ap[0], 100.0 * ap[1], 100.0 * ap[2]);
    }
    catch (const cv::Exception& e)
    {
        die(e.err);
    }
    return 0;
}
