// This file is part of the mlsd module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.

// The squares mode: output maps -> squares, after the official pred_squares (navervision/mlsd
// utils.py). It is a heuristic over the line segments, not part of the paper; the aim is the
// official best square, so its arithmetic is followed where it changes the result (see each step),
// in double as NumPy computes it, on the output map's grid.

#include "../precomp.hpp"

#include <array>
#include <cfloat>
#include <climits>
#include <limits>
#include <map>
#include <set>

namespace cv {
namespace mlsd {

SquareParams::SquareParams()
    : scoreThreshold(0.06f), topK(200), outsideRatio(0.28f), insideRatio(0.45f), wOverlap(0.f), wDegree(1.95f),
      wLength(0.f), wArea(1.86f), wCenter(0.14f), distinctSquares(true)
{
}

SquareParams SquareParams::official()
{
    SquareParams p;
    p.distinctSquares = false;
    return p;
}

void SquareParams::read(const FileNode& fn)
{
    if (fn.empty())
        return;
    auto get = [&fn](const char* name, float& v) { if (!fn[name].empty()) fn[name] >> v; };
    get("scoreThreshold", scoreThreshold);
    if (!fn["topK"].empty()) fn["topK"] >> topK;
    get("outsideRatio", outsideRatio);
    get("insideRatio", insideRatio);
    get("wOverlap", wOverlap);
    get("wDegree", wDegree);
    get("wLength", wLength);
    get("wArea", wArea);
    get("wCenter", wCenter);
    if (!fn["distinctSquares"].empty())
    {
        int v = 0;
        fn["distinctSquares"] >> v;
        distinctSquares = v != 0;
    }
}

void SquareParams::write(FileStorage& fs) const
{
    fs << "scoreThreshold" << scoreThreshold << "topK" << topK << "outsideRatio" << outsideRatio
       << "insideRatio" << insideRatio << "wOverlap" << wOverlap << "wDegree" << wDegree << "wLength" << wLength
       << "wArea" << wArea << "wCenter" << wCenter << "distinctSquares" << int(distinctSquares);
}

namespace {

// The official function's fixed choices.
const double kMinLengthMap = 20.0;  // segment length threshold, output-map px
const int kThetaBins = 360 / 2 + 1;  // accumulator columns (angle quantised by 2 degrees)
const int kSuppression = 2;          // half of the 5 x 5 suppression / merge window
const size_t kMaxSquares = 100000;   // safety bound (not official), see decodeSquares' doc
const double kPi = 3.14159265358979323846;

// End points in output-map px, float64 as the official NumPy code computes them.
struct MapSegment
{
    double x1, y1, x2, y2;
};

struct Corner
{
    int x, y;             // the intersection, truncated
    int i, j;             // the two merged lines, i < j
    Vec2d toFirst, toSecond;  // its distances to line i's and line j's ends, nearer first
};

// NumPy's float64 -> int32 cast on x86: truncation, and INT_MIN ("integer indefinite") for NaN and
// values out of range (near-parallel lines give huge intersections).
int truncToInt(double v)
{
    if (!(v > -2147483649.0 && v < 2147483648.0))
        return INT_MIN;
    return int(v);
}

// Python's float floor division (a // b), as NumPy computes it.
double floorDiv(double a, double b)
{
    const double mod = std::fmod(a, b);
    double div = (a - mod) / b;
    if (mod != 0 && ((b < 0) != (mod < 0)))
        div -= 1.0;
    if (div == 0)
        return std::copysign(0.0, a / b);
    double f = std::floor(div);
    if (div - f > 0.5)
        f += 1.0;
    return f;
}

double degrees(double y, double x)
{
    return std::atan2(y, x) * 180 / kPi;
}

// Step 1: centres -> segments in map px (score > threshold, longer than 20 map px).
std::vector<MapSegment> mapSegments(const Mat& maps, const SquareParams& p)
{
    std::vector<float> score;
    const std::vector<detail::Centre> centres = detail::topCentres(maps, p.topK, score);
    const int w = maps.size[3];
    const float* dxs = maps.ptr<float>(0, detail::kTpStartDx);
    const float* dys = maps.ptr<float>(0, detail::kTpStartDy);
    const float* dxe = maps.ptr<float>(0, detail::kTpEndDx);
    const float* dye = maps.ptr<float>(0, detail::kTpEndDy);
    std::vector<MapSegment> segs;
    for (const detail::Centre& c : centres)
    {
        const int i = c.index, x = i % w, y = i / w;
        // float32, as the official dist_map.
        const float ex = dxs[i] - dxe[i], ey = dys[i] - dye[i];
        if (!(c.score > p.scoreThreshold) || !(std::sqrt(ex * ex + ey * ey) > float(kMinLengthMap)))
            continue;
        MapSegment s{x + double(dxs[i]), y + double(dys[i]), x + double(dxe[i]), y + double(dye[i])};
        // A broken model's maps can hold NaN or absurd displacements; no real segment ends a
        // million map px away, and such values would only poison the Hough space.
        const double lim = 1e6;
        if (!(std::abs(s.x1) < lim && std::abs(s.y1) < lim && std::abs(s.x2) < lim && std::abs(s.y2) < lim))
            continue;
        segs.push_back(s);
    }
    return segs;
}

// Step 2: Hough-space merge. Each segment votes for the cell (distance of its line to the map's
// origin // 1, angle // 2 degrees); a cell that is the maximum of its 5 x 5 window (ties keep
// every tied cell, like the official max-pool test) becomes one merged line: the bounding box of
// all end points in its window, as a diagonal chosen by the cell's first segment's angle.
std::vector<MapSegment> mergeSegments(const std::vector<MapSegment>& segs)
{
    struct Cell
    {
        std::vector<int> members;  // segment indices, ascending (the first is NumPy's unique index)
    };
    std::map<int64_t, Cell> cells;  // key = row * kThetaBins + column, the flattened index
    std::vector<double> theta(segs.size());
    for (size_t k = 0; k < segs.size(); k++)
    {
        const MapSegment& s = segs[k];
        const double dx = s.x1 - s.x2, dy = s.y1 - s.y2;
        const double a = dy, b = -dx, c = a * s.x1 + b * s.y1;
        const double d = std::abs(-c) / std::sqrt(a * a + b * b + 1e-10);
        double t = degrees(dx, dy);
        if (t < 0.0)
            t += 180;
        theta[k] = t;
        const int64_t row = int64_t(floorDiv(d, 1.0)), col = int64_t(floorDiv(t, 2.0));
        cells[row * kThetaBins + col].members.push_back(int(k));
    }
    auto countAt = [&cells](int64_t row, int64_t col) -> const Cell* {
        if (row < 0 || col < 0 || col >= kThetaBins)
            return nullptr;  // outside the accumulator (the official one holds nothing there)
        auto it = cells.find(row * kThetaBins + col);
        return it == cells.end() ? nullptr : &it->second;
    };

    struct Peak
    {
        size_t votes;
        int64_t key;
    };
    std::vector<Peak> peaks;
    for (const auto& kv : cells)
    {
        const int64_t row = kv.first / kThetaBins, col = kv.first % kThetaBins;
        const size_t votes = kv.second.members.size();
        bool isMax = true;
        for (int oy = -kSuppression; oy <= kSuppression && isMax; oy++)
            for (int ox = -kSuppression; ox <= kSuppression; ox++)
            {
                const Cell* n = countAt(row + oy, col + ox);
                if (n && n->members.size() > votes) { isMax = false; break; }
            }
        if (isMax)
            peaks.push_back(Peak{votes, kv.first});
    }
    // tf.math.top_k order: more votes first, then the lower flattened index.
    std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.votes > b.votes; });

    std::vector<MapSegment> merged;
    for (const Peak& pk : peaks)
    {
        const int64_t row = pk.key / kThetaBins, col = pk.key % kThetaBins;
        double xMin = DBL_MAX, yMin = DBL_MAX, xMax = -DBL_MAX, yMax = -DBL_MAX;
        for (int oy = -kSuppression; oy <= kSuppression; oy++)
            for (int ox = -kSuppression; ox <= kSuppression; ox++)
            {
                const Cell* n = countAt(row + oy, col + ox);
                if (!n)
                    continue;
                for (int m : n->members)
                {
                    const MapSegment& s = segs[m];
                    xMin = std::min(xMin, std::min(s.x1, s.x2));
                    xMax = std::max(xMax, std::max(s.x1, s.x2));
                    yMin = std::min(yMin, std::min(s.y1, s.y2));
                    yMax = std::max(yMax, std::max(s.y1, s.y2));
                }
            }
        const double deg = theta[cells[pk.key].members.front()];
        merged.push_back(deg >= 90 ? MapSegment{xMin, yMax, xMax, yMin} : MapSegment{xMin, yMin, xMax, yMax});
    }
    return merged;
}

// The merged lines as step 3 and 4 see them: ax + by = c, length, centre.
struct LineGeometry
{
    int n;
    std::vector<double> a, b, c, length;
    std::vector<Point2d> centre;
    const std::vector<MapSegment>& lines;

    explicit LineGeometry(const std::vector<MapSegment>& l) : n(int(l.size())), a(n), b(n), c(n), length(n), centre(n), lines(l)
    {
        for (int k = 0; k < n; k++)
        {
            const MapSegment& s = l[k];
            const double dx = s.x1 - s.x2, dy = s.y1 - s.y2;
            length[k] = std::sqrt(dx * dx + dy * dy);
            centre[k] = Point2d((s.x1 + s.x2) / 2.0, (s.y1 + s.y2) / 2.0);
            a[k] = dy;
            b[k] = -dx;
            c[k] = a[k] * s.x1 + b[k] * s.y1;
        }
    }

    // The official intersection: Cramer's rule with 1e-10 added to the determinant, truncated.
    Point intersection(int i, int j) const
    {
        const double det = a[i] * b[j] - a[j] * b[i];
        const double iy = (a[i] * c[j] - a[j] * c[i]) / (det + 1e-10);
        const double ix = (c[i] * b[j] - c[j] * b[i]) / (det + 1e-10);
        return Point(truncToInt(ix), truncToInt(iy));
    }

    // Distances of @p p to line @p k's two ends, nearer first.
    Vec2d endDistances(Point p, int k) const
    {
        const MapSegment& s = lines[k];
        // sqrt of the sum of squares, as NumPy: hypot() can differ in the last bit, and the
        // distances are compared with the lines' lengths.
        const double d1 = std::sqrt((p.x - s.x1) * (p.x - s.x1) + (p.y - s.y1) * (p.y - s.y1));
        const double d2 = std::sqrt((p.x - s.x2) * (p.x - s.x2) + (p.y - s.y2) * (p.y - s.y2));
        return d1 <= d2 ? Vec2d(d1, d2) : Vec2d(d2, d1);
    }
};

// Step 3: corner candidates, by class 0..3 (top-left, top-right, bottom-right, bottom-left).
void findCorners(const LineGeometry& g, const SquareParams& p, std::vector<Corner> byClass[4],
                 std::vector<Point>& candidates)
{
    // An intersection near a line's end: beyond the end by at most outsideRatio of its length,
    // or inside it within insideRatio of its length of the nearer end.
    auto nearEnd = [&p](const Vec2d& dist, double len) {
        return (dist[1] >= len && dist[0] <= len * p.outsideRatio) || (dist[1] <= len && dist[0] <= len * p.insideRatio);
    };
    const int n = g.n;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
        {
            const Point q = g.intersection(i, j);
            // Directions from the corner to the two lines' centres, in [0, 360).
            double d1 = degrees(g.centre[i].y - q.y, g.centre[i].x - q.x);
            double d2 = degrees(g.centre[j].y - q.y, g.centre[j].x - q.x);
            if (d1 < 0.0) d1 += 360;
            if (d2 < 0.0) d2 += 360;
            double diff = std::abs(d1 - d2);
            if (diff > 180)
                diff = 360 - diff;
            if (!(diff > 60 && diff < 120))
                continue;
            const Vec2d toFirst = g.endDistances(q, i), toSecond = g.endDistances(q, j);
            if (!nearEnd(toFirst, g.length[i]) || !nearEnd(toSecond, g.length[j]))
                continue;
            const double lo = std::min(d1, d2), hi = std::max(d1, d2);
            int cls;
            if ((lo >= 0 && lo <= 45 && hi >= 45 && hi <= 120) || (hi >= 315 && lo >= 45 && lo <= 120))
                cls = 0;
            else if (lo >= 45 && lo <= 125 && hi >= 125 && hi <= 225)
                cls = 1;
            else if (lo >= 125 && lo <= 225 && hi >= 225 && hi <= 315)
                cls = 2;
            else if ((lo >= 0 && lo <= 45 && hi >= 225 && hi <= 315) || (hi >= 315 && lo >= 225 && lo <= 315))
                cls = 3;
            else
                continue;
            byClass[cls].push_back(Corner{q.x, q.y, i, j, toFirst, toSecond});
            candidates.push_back(q);
        }
}

struct Square
{
    int corner[4];  // index into byClass[k]
    int side[4];    // the merged line of sides 0-1, 1-2, 2-3, 3-0
};

// The line that @p a shares with @p b (a's first line first), or -1.
int sharedLine(const Corner& a, const Corner& b)
{
    if (a.i == b.i || a.i == b.j) return a.i;
    if (a.j == b.i || a.j == b.j) return a.j;
    return -1;
}

// Step 4a: every chain 0-1-2-3-0 of corners whose consecutive corners share a line, in the
// official nested-loop order (corner 0, then 1, 2, 3, each in candidate order).
std::vector<Square> chainCorners(const std::vector<Corner> byClass[4], int nLines)
{
    // Corners of each class by line, in candidate order, so that a chain only visits connected corners.
    std::vector<std::vector<int>> byLine[4];
    for (int k = 0; k < 4; k++)
    {
        byLine[k].resize(nLines);
        for (int c = 0; c < int(byClass[k].size()); c++)
        {
            byLine[k][byClass[k][c].i].push_back(c);
            byLine[k][byClass[k][c].j].push_back(c);
        }
    }
    auto connected = [&](int k, const Corner& from, std::vector<int>& out) {
        out = byLine[k][from.i];
        out.insert(out.end(), byLine[k][from.j].begin(), byLine[k][from.j].end());
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
    };
    std::vector<Square> squares;
    std::vector<int> next1, next2, next3;
    for (int c0 = 0; c0 < int(byClass[0].size()) && squares.size() < kMaxSquares; c0++)
    {
        const Corner& k0 = byClass[0][c0];
        connected(1, k0, next1);
        for (int c1 : next1)
        {
            const Corner& k1 = byClass[1][c1];
            connected(2, k1, next2);
            for (int c2 : next2)
            {
                const Corner& k2 = byClass[2][c2];
                connected(3, k2, next3);
                for (int c3 : next3)
                {
                    const Corner& k3 = byClass[3][c3];
                    const int closing = sharedLine(k3, k0);
                    if (closing < 0 || squares.size() >= kMaxSquares)
                        continue;
                    squares.push_back(Square{{c0, c1, c2, c3},
                                             {sharedLine(k0, k1), sharedLine(k1, k2), sharedLine(k2, k3), closing}});
                }
            }
        }
    }
    return squares;
}

// Step 4b: the official score of each chain.
std::vector<double> scoreSquares(const std::vector<Square>& squares, const std::vector<Corner> byClass[4],
                                 const LineGeometry& g, const SquareParams& p, Size mapSize)
{
    const size_t ns = squares.size();
    std::vector<double> overlap(ns), degree(ns), length(ns), area(ns);
    const Point2d mapCentre(mapSize.width / 2, mapSize.height / 2);
    double centreSq = 0;
    for (size_t s = 0; s < ns; s++)
    {
        const Corner* c[4];
        for (int k = 0; k < 4; k++)
            c[k] = &byClass[k][squares[s].corner[k]];

        // Coverage: each side is its line, extended to a corner that lies beyond the line's end
        // or cut back to one that lies inside it.
        double cover = 0, perimeter = 0, side[4];
        for (int k = 0; k < 4; k++)
        {
            const int line = squares[s].side[k];
            double len = g.length[line], coverTerm = len, periTerm = len;
            for (const Corner* end : {c[k], c[(k + 1) % 4]})
            {
                const Vec2d& dist = line == end->i ? end->toFirst : end->toSecond;
                const bool outside = dist[1] > len;
                coverTerm += (outside ? 0 : -1) * dist[0];
                periTerm += (outside ? 1 : -1) * dist[0];
            }
            cover += coverTerm;
            perimeter += periTerm;
            side[k] = periTerm;
        }
        overlap[s] = cover / perimeter;

        // Opposite angles (0 vs 2, 1 vs 3) and opposite sides.
        double angle[4];
        for (int k = 0; k < 4; k++)
        {
            const Corner& prev = *c[(k + 3) % 4];
            const Corner& next = *c[(k + 1) % 4];
            const double v1x = prev.x - c[k]->x, v1y = prev.y - c[k]->y, v2x = next.x - c[k]->x, v2y = next.y - c[k]->y;
            const double n1 = std::sqrt(v1x * v1x + v1y * v1y) + 1e-10, n2 = std::sqrt(v2x * v2x + v2y * v2y) + 1e-10;
            angle[k] = std::acos((v1x / n1) * (v2x / n2) + (v1y / n1) * (v2y / n2)) * 180 / kPi;
        }
        double r1 = angle[0] / angle[2], r2 = angle[1] / angle[3];
        if (r1 > 1.0) r1 = 1 / r1;
        if (r2 > 1.0) r2 = 1 / r2;
        degree[s] = (r1 + r2) / 2;
        const double l1 = side[2] > side[0] ? side[0] / side[2] : side[2] / side[0];
        const double l2 = side[3] > side[1] ? side[1] / side[3] : side[3] / side[1];
        length[s] = (l1 + l2) / 2;

        // Shoelace area, in integers as the official corners are.
        int64_t twice = 0;
        for (int k = 0; k < 4; k++)
            twice += int64_t(c[k]->x) * c[(k + 1) % 4]->y - int64_t(c[k]->y) * c[(k + 1) % 4]->x;
        area[s] = 0.5 * std::abs(double(twice)) / (double(mapSize.width) * mapSize.height);

        const double cx = (c[0]->x + c[1]->x + c[2]->x + c[3]->x) / 4.0, cy = (c[0]->y + c[1]->y + c[2]->y + c[3]->y) / 4.0;
        centreSq += (mapCentre.x - cx) * (mapCentre.x - cx) + (mapCentre.y - cy) * (mapCentre.y - cy);
    }
    // Official quirk: one distance over all the image's squares together, hence the
    // same centre term for each of them.
    const double centre = std::sqrt(centreSq) / (std::sqrt(double(mapSize.width) * mapSize.height) / std::sqrt(2.0));
    double maxOverlap = -DBL_MAX;
    bool overlapNaN = false;
    for (double v : overlap)
    {
        overlapNaN |= std::isnan(v);
        maxOverlap = std::max(maxOverlap, v);
    }
    std::vector<double> score(ns);
    for (size_t s = 0; s < ns; s++)
    {
        const double ov = overlapNaN ? std::numeric_limits<double>::quiet_NaN() : overlap[s] / maxOverlap;
        score[s] = p.wOverlap * ov + p.wDegree * degree[s] + p.wArea * area[s] - p.wCenter * centre + p.wLength * length[s];
    }
    return score;
}

void checkSquareParams(const SquareParams& p)
{
    if (!(p.scoreThreshold >= 0.f && p.scoreThreshold <= 1.f))
        CV_Error(Error::StsOutOfRange, "mlsd: SquareParams::scoreThreshold must be in [0, 1], got " + std::to_string(p.scoreThreshold));
    if (p.topK < 1 || p.topK > 100000)
        CV_Error(Error::StsOutOfRange, "mlsd: SquareParams::topK must be in [1, 100000], got " + std::to_string(p.topK));
    if (!(p.outsideRatio >= 0.f) || !(p.insideRatio >= 0.f) || std::isinf(p.outsideRatio) || std::isinf(p.insideRatio))
        CV_Error(Error::StsOutOfRange, "mlsd: SquareParams::outsideRatio and insideRatio must be finite and >= 0");
    for (float w : {p.wOverlap, p.wDegree, p.wLength, p.wArea, p.wCenter})
        if (!std::isfinite(w))
            CV_Error(Error::StsOutOfRange, "mlsd: SquareParams weights must be finite");
}

} // namespace

void decodeSquares(InputArray _maps, Size inputSize, Size imageSize, const SquareParams& params,
                   OutputArrayOfArrays _squares, OutputArray _scores, OutputArray _lines, OutputArray _corners)
{
    CV_TRACE_FUNCTION();
    checkSquareParams(params);
    Mat maps = detail::checkOutputMaps(_maps, "decodeSquares");
    if (inputSize.width <= 0 || inputSize.height <= 0 || imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error(Error::StsBadArg, "mlsd: decodeSquares needs positive input and image sizes");
    const Size mapSize(maps.size[3], maps.size[2]);

    const std::vector<MapSegment> merged = mergeSegments(mapSegments(maps, params));
    const LineGeometry geometry(merged);
    std::vector<Corner> byClass[4];
    std::vector<Point> candidates;
    findCorners(geometry, params, byClass, candidates);
    const std::vector<Square> squares = chainCorners(byClass, int(merged.size()));
    const std::vector<double> score = scoreSquares(squares, byClass, geometry, params, mapSize);

    // NumPy's argsort puts NaN last and the official code reverses it: NaN first, then
    // descending; equal scores in reverse candidate order.
    std::vector<int> order(squares.size());
    for (size_t s = 0; s < order.size(); s++)
        order[s] = int(order.size() - 1 - s);
    std::stable_sort(order.begin(), order.end(), [&score](int a, int b) {
        const bool na = std::isnan(score[a]), nb = std::isnan(score[b]);
        if (na || nb)
            return na && !nb;
        return score[a] > score[b];
    });

    // Map px -> input px -> image px per axis, as the official code: (v * 2) / S * W, the
    // corners then truncated to integers.
    const double inX = double(inputSize.width) / mapSize.width, inY = double(inputSize.height) / mapSize.height;
    auto toImageX = [&](double v) { return v * inX / inputSize.width * imageSize.width; };
    auto toImageY = [&](double v) { return v * inY / inputSize.height * imageSize.height; };
    auto toImage = [&](Point q) { return Point(truncToInt(toImageX(q.x)), truncToInt(toImageY(q.y))); };
    auto cornersOf = [&](int square) {
        std::array<Point, 4> q;
        for (int k = 0; k < 4; k++)
        {
            const Corner& c = byClass[k][squares[square].corner[k]];
            q[k] = toImage(Point(c.x, c.y));
        }
        return q;
    };
    if (params.distinctSquares)
    {
        // The first (best) of each set of four returned corners stays, the order is kept.
        auto less = [](const std::array<Point, 4>& a, const std::array<Point, 4>& b) {
            for (int k = 0; k < 4; k++)
            {
                if (a[k].x != b[k].x) return a[k].x < b[k].x;
                if (a[k].y != b[k].y) return a[k].y < b[k].y;
            }
            return false;
        };
        std::set<std::array<Point, 4>, decltype(less)> seen(less);
        std::vector<int> distinct;
        for (int s : order)
            if (seen.insert(cornersOf(s)).second)
                distinct.push_back(s);
        order.swap(distinct);
    }

    if (_squares.needed())
    {
        _squares.create(int(order.size()), 1, CV_32SC2, -1, true);
        for (size_t s = 0; s < order.size(); s++)
        {
            _squares.create(4, 1, CV_32SC2, int(s), true);
            Mat q = _squares.getMat(int(s));
            const std::array<Point, 4> corners = cornersOf(order[s]);
            for (int k = 0; k < 4; k++)
                q.at<Point>(k) = corners[k];
        }
    }
    if (_scores.needed())
    {
        Mat m(1, int(order.size()), CV_32F);
        for (size_t s = 0; s < order.size(); s++)
            m.at<float>(int(s)) = float(score[order[s]]);
        detail::writeOutput(m, _scores);
    }
    if (_lines.needed())
    {
        Mat m(1, int(merged.size()), CV_32FC4);
        for (size_t k = 0; k < merged.size(); k++)
            m.at<Vec4f>(int(k)) = Vec4f(float(toImageX(merged[k].x1)), float(toImageY(merged[k].y1)),
                                        float(toImageX(merged[k].x2)), float(toImageY(merged[k].y2)));
        detail::writeOutput(m, _lines);
    }
    if (_corners.needed())
    {
        Mat m(1, int(candidates.size()), CV_32SC2);
        for (size_t k = 0; k < candidates.size(); k++)
            m.at<Point>(int(k)) = toImage(candidates[k]);
        detail::writeOutput(m, _corners);
    }
}

}} // namespace cv::mlsd
