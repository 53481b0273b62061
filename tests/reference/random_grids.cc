#include "tests/reference/random_grids.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace parapath::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;

class Painter {
 public:
  Painter(RawGrid* grid, std::mt19937_64* rng) : g_(*grid), rng_(*rng) {}

  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double Real(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  bool Chance(double p) { return Real(0, 1) < p; }

  void Set(int row, int col, int8_t value) {
    if (row < 0 || col < 0 || row >= static_cast<int>(g_.height) ||
        col >= static_cast<int>(g_.width)) {
      return;
    }
    g_.cells[static_cast<size_t>(row) * g_.width + static_cast<size_t>(col)] = value;
  }
  void Fill(int8_t value) { std::fill(g_.cells.begin(), g_.cells.end(), value); }
  void Rect(int r0, int c0, int r1, int c1, int8_t value) {
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) Set(r, c, value);
    }
  }
  void Disc(int rc, int cc, double radius, int8_t value) {
    const int k = static_cast<int>(std::ceil(radius));
    for (int r = rc - k; r <= rc + k; ++r) {
      for (int c = cc - k; c <= cc + k; ++c) {
        if (std::hypot(r - rc, c - cc) <= radius) Set(r, c, value);
      }
    }
  }
  int w() const { return static_cast<int>(g_.width); }
  int h() const { return static_cast<int>(g_.height); }

 private:
  RawGrid& g_;
  std::mt19937_64& rng_;
};

void Blobs(Painter& p) {
  for (int n = p.Int(3, 14); n > 0; --n) {
    const int8_t value = p.Chance(0.2) ? int8_t{-1} : int8_t{100};
    if (p.Chance(0.5)) {
      p.Disc(p.Int(0, p.h() - 1), p.Int(0, p.w() - 1), p.Real(0.5, p.w() / 6.0), value);
    } else {
      const int r = p.Int(0, p.h() - 1);
      const int c = p.Int(0, p.w() - 1);
      p.Rect(r, c, r + p.Int(0, p.h() / 5), c + p.Int(0, p.w() / 5), value);
    }
  }
}

void Noise(Painter& p) {
  const double occupied = p.Real(0.03, 0.25);
  const double unknown = p.Real(0.0, 0.06);
  for (int r = 0; r < p.h(); ++r) {
    for (int c = 0; c < p.w(); ++c) {
      const double x = p.Real(0, 1);
      if (x < occupied) {
        p.Set(r, c, 100);
      } else if (x < occupied + unknown) {
        p.Set(r, c, -1);
      }
    }
  }
}

// Free rooms walled in an unknown region, joined by one-cell corridors, with
// obstacle islands inside.
void Rooms(Painter& p) {
  p.Fill(-1);
  struct Room {
    int r0, c0, r1, c1;
  };
  std::vector<Room> rooms;
  for (int n = p.Int(2, 4); n > 0; --n) {
    const int rh = p.Int(3, std::max(3, p.h() / 3));
    const int rw = p.Int(3, std::max(3, p.w() / 3));
    const int r0 = p.Int(1, std::max(1, p.h() - rh - 2));
    const int c0 = p.Int(1, std::max(1, p.w() - rw - 2));
    rooms.push_back({r0, c0, r0 + rh - 1, c0 + rw - 1});
    p.Rect(r0 - 1, c0 - 1, r0 + rh, c0 + rw, 100);
  }
  for (const Room& room : rooms) p.Rect(room.r0, room.c0, room.r1, room.c1, 0);
  // Corridors between room centres (L-shaped, one cell wide).
  for (size_t i = 1; i < rooms.size(); ++i) {
    const int ra = (rooms[i - 1].r0 + rooms[i - 1].r1) / 2;
    const int ca = (rooms[i - 1].c0 + rooms[i - 1].c1) / 2;
    const int rb = (rooms[i].r0 + rooms[i].r1) / 2;
    const int cb = (rooms[i].c0 + rooms[i].c1) / 2;
    for (int c = std::min(ca, cb); c <= std::max(ca, cb); ++c) p.Set(ra, c, 0);
    for (int r = std::min(ra, rb); r <= std::max(ra, rb); ++r) p.Set(r, cb, 0);
  }
  // Islands inside rooms: single cells, small blocks, unknown specks.
  for (const Room& room : rooms) {
    for (int n = p.Int(0, 3); n > 0; --n) {
      const int r = p.Int(room.r0, room.r1);
      const int c = p.Int(room.c0, room.c1);
      if (p.Chance(0.5)) {
        p.Set(r, c, p.Chance(0.8) ? int8_t{100} : int8_t{-1});
      } else {
        p.Rect(r, c, std::min(r + 1, room.r1), std::min(c + 1, room.c1), 100);
      }
    }
  }
}

// Cells that touch only at a corner: diagonal staircases and checker pairs.
void Diagonal(Painter& p) {
  for (int n = p.Int(2, 8); n > 0; --n) {
    const int r = p.Int(0, p.h() - 1);
    const int c = p.Int(0, p.w() - 1);
    const int len = p.Int(2, std::max(2, p.w() / 2));
    const int dc = p.Chance(0.5) ? 1 : -1;
    for (int i = 0; i < len; ++i) p.Set(r + i, c + dc * i, 100);
  }
  for (int n = p.Int(2, 10); n > 0; --n) {
    const int r = p.Int(0, p.h() - 2);
    const int c = p.Int(0, p.w() - 2);
    if (p.Chance(0.5)) {
      p.Set(r, c, 100);
      p.Set(r + 1, c + 1, 100);
    } else {
      p.Set(r, c + 1, 100);
      p.Set(r + 1, c, 100);
    }
  }
}

// Occupied rock with one-cell corridors dug by random walks (some two wide).
void Corridors(Painter& p) {
  p.Fill(100);
  for (int n = p.Int(2, 5); n > 0; --n) {
    int r = p.Int(1, p.h() - 2);
    int c = p.Int(1, p.w() - 2);
    const bool wide = p.Chance(0.25);
    for (int steps = p.Int(p.w(), 4 * p.w()); steps > 0; --steps) {
      p.Set(r, c, 0);
      if (wide) p.Set(r + 1, c, 0);
      if (p.Chance(0.5)) {
        c = std::clamp(c + (p.Chance(0.5) ? 1 : -1), 1, p.w() - 2);
      } else {
        r = std::clamp(r + (p.Chance(0.5) ? 1 : -1), 1, p.h() - 2);
      }
    }
  }
}

// Occupancies 0..100 in patches, as map_server's scale mode makes them.
void Scale(Painter& p) {
  for (int n = p.Int(4, 16); n > 0; --n) {
    p.Disc(p.Int(0, p.h() - 1), p.Int(0, p.w() - 1), p.Real(0.5, p.w() / 7.0),
           static_cast<int8_t>(p.Int(1, 100)));
  }
}

}  // namespace

RandomGrid MakeRandomGrid(uint64_t seed, int max_side) {
  std::mt19937_64 rng(seed * 0x9e3779b97f4a7c15ULL + 12345);
  RandomGrid out;
  RawGrid& g = out.grid;
  Painter p(&g, &rng);
  g.width = static_cast<uint32_t>(p.Int(6, std::max(6, max_side)));
  g.height = static_cast<uint32_t>(p.Int(6, std::max(6, max_side)));
  const double resolutions[] = {0.05, 0.1, 0.25, 1.0, 2.5};
  g.resolution = resolutions[p.Int(0, 4)];
  g.origin_x = p.Real(-20, 20);
  g.origin_y = p.Real(-20, 20);
  g.yaw = p.Chance(0.5) ? 0.0 : p.Real(-kPi, kPi);
  g.cells.assign(static_cast<size_t>(g.width) * g.height, 0);
  switch (seed % 6) {
    case 0:
      out.kind = "blobs";
      Blobs(p);
      break;
    case 1:
      out.kind = "noise";
      Noise(p);
      break;
    case 2:
      out.kind = "rooms";
      Rooms(p);
      break;
    case 3:
      out.kind = "diagonal";
      Diagonal(p);
      Blobs(p);
      break;
    case 4:
      out.kind = "corridors";
      Corridors(p);
      break;
    default:
      out.kind = "scale";
      Scale(p);
      break;
  }
  g.occupied_threshold = p.Chance(0.7) ? 65 : p.Int(20, 95);
  g.unknown_is_free = p.Chance(0.2);
  const double x = p.Real(0, 1);
  out.simplify = x < 0.6 ? 0.0 : x < 0.8 ? 0.5 * g.resolution : 2.0 * g.resolution;
  return out;
}

}  // namespace parapath::reference
