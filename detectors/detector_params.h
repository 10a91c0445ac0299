#pragma once
// Parameters of the two detectors: plain values with defaults for an 8-bit mono frame of a few
// megapixels (the paper's 3296 x 2472 and the AOT 2448 x 2048 cameras, ~0.3-0.5 mrad/px).
// validate() names every violated constraint with its key, value and allowed range; the YAML
// loader in config/ fills these structs and calls it. Sizes are in pixels of the frame.

#include <string>
#include <vector>

#include "detectors/ground_tether.h"

namespace aotrack::detectors {

enum class ElementShape { kRect, kEllipse, kCross, kLinePair };

// A structuring element. Odd sizes only (anchor at the centre). Rectangles are separable and
// the fastest; ellipses and crosses are several times slower in OpenCV (docs/results.md).
// kLinePair is a point-target element for the top-hats (StripMorphology::apply_line_pair): a
// horizontal line of width_px and a vertical line of height_px, the response being the smaller
// of the two top-hats, so that strips and edges long in either direction give none. Each line
// is a sparse table of max/min passes; what the pair costs beyond the rectangle is in
// docs/results.md.
struct StructuringElement {
  ElementShape shape = ElementShape::kRect;
  int width_px = 15;   // 3..63, odd
  int height_px = 15;  // 3..63, odd
};

// Per-tile robust noise estimate and threshold of a non-negative 8-bit response.
// Per tile: median m and upper scale s = Q(0.8413) - m (one sigma for Gaussian noise), from a
// histogram of every `subsample`-th pixel in both directions; threshold = max(min_threshold_dn,
// m + k_sigma * max(s, min_sigma_dn)). Tiles with fewer than min_valid_fraction valid pixels
// borrow the median threshold of their valid neighbours (or of the frame).
struct TileNoiseParams {
  int tile_px = 128;                // 16..1024
  int subsample = 2;                // 1..8
  double k_sigma = 6.0;             // 1..50
  double min_sigma_dn = 1.0;        // 0.1..50
  double min_threshold_dn = 6.0;    // 1..255
  double min_valid_fraction = 0.2;  // 0.01..1
};

// Connected components of above-threshold pixels, grouping and limits.
struct BlobParams {
  int min_area_px = 1;              // 1..10000
  int max_area_px = 20000;          // >= min_area_px
  double max_elongation = 12.0;     // box long side / short side; 1..1000
  double merge_radius_px = 12.0;    // components closer than this join the stronger one; 0..500
  int max_detections = 64;          // strongest kept per frame; 1..100000
  // A tile with more above-threshold pixels than this fraction is clutter: its candidates are
  // dropped and counted (keeps terrain texture and parallax from flooding). 0..1
  double max_tile_fraction = 0.05;
  int max_candidates = 200000;      // above-threshold pixels kept per frame (then clutter); >= 1
};

struct MorphologicalParams {
  // Black top-hat close(I) - I (dark objects) and white top-hat I - open(I) (bright objects).
  // The line pair keeps cloud strips and the sky gaps between them, thinner than the element
  // in one direction only, out of the response (a rectangle passes them: an aircraft flying
  // between strips was lost in its tile's clutter).
  StructuringElement close_element{ElementShape::kLinePair, 15, 15};
  StructuringElement open_element{ElementShape::kLinePair, 15, 15};
  bool detect_dark = true;
  bool detect_bright = true;
  int sky_margin_px = 6;  // the sky mask is eroded by this before use; 0..200
  // Local clutter test: the image in a ring around each blob (from clutter_gap_px to
  // clutter_gap_px + clutter_ring_px outside its box, searched pixels only) has a robust spread
  // s = (Q75 - Q25) / 1.349; the blob is kept only if its contrast >= min_clutter_ratio * s.
  // Rejects cloud protrusions and edge fragments, which sit next to large grey-level steps.
  // 0 turns it off. 0..100; gap 0..50; ring 1..100.
  double min_clutter_ratio = 3.0;
  int clutter_gap_px = 3;
  int clutter_ring_px = 8;
  // Size test: a top-hat passes whatever is narrower than its element in one direction, so a
  // thin bright cloud strip or the sky gap between two strips responds along its whole length.
  // A group whose box is wider than max_size_factor x the element's width, or taller than
  // max_size_factor x its height (the element of the group's polarity), is not a compact
  // object the element was chosen for and is dropped. An aircraft outgrows the limit only at
  // close range (15 px element, factor 2: 30 px, an 11 m wingspan at ~1 km with the 8 MP
  // camera), where the differencing detector sees it. 0 turns it off; 1..100.
  double max_size_factor = 2.0;
  // Larger targets: the same operator and tests on an area-downsampled pyramid (factor 2 per
  // level, sky and flare masks downsampled with it), each level adding only the objects of its
  // own size band, those the finer level's size test dropped: a box larger than half the size
  // limit at that level, i.e. (S 2^(l-1), S 2^l] full-resolution px with S = max_size_factor x
  // the element (30 px; up to 480 px with 4 levels). A level whose image would be narrower than
  // 8 elements is skipped. Coarse levels do not merge neighbouring components (blobs.
  // merge_radius_px), and a coarse detection replaces the finer ones inside its box (pieces of
  // it: a wing, a rotor).
  // Needs the size test (max_size_factor > 0). 0: full resolution only; 0..6.
  int pyramid_levels = 4;
  // Bright objects on the coarse levels too. Off: large bright blobs in the sky are clouds far
  // more often than sunlit aircraft (docs/detectors.md); a large aircraft against the sky is
  // darker than it nearly always.
  bool pyramid_bright = false;
  // A coarse-level object must have a sharp outline: its largest step between neighbouring
  // pixels of the level at least this fraction of its contrast (a darker patch of overcast
  // fades out over many pixels; the AOT frames' ratios in docs/detectors.md).
  // 0 turns it off; 0..1.
  double pyramid_min_edge_ratio = 0.6;
  // A coarse-level dark object must reach below this quantile of the searched sky's grey levels
  // (a gap between bright clouds is the sky itself, no darker than it). 0 turns it off; 0..0.5.
  double pyramid_dark_sky_quantile = 0.1;
  // Tops of masts, poles and trees above the horizon (detectors/ground_tether.h): a detection
  // joined to the ground below it by a thin body is dropped. Needs a sky mask.
  bool reject_tethered = true;
  TetherParams tether;
  // Isolation test: a compact object's top-hat peak is most of the image's grey-level range
  // (max - min) over its box grown by isolation_margin_px, while a piece of a larger structure
  // (a cloud's protrusion or wisp, the rim of a gap between strips) responds with a part of
  // the range that structure spans there. A group is kept only if its contrast >=
  // min_peak_fraction x that range (searched pixels only). 0 turns it off; 0..1; margin 1..50.
  double min_peak_fraction = 0.6;
  int isolation_margin_px = 3;
  // Row strips for the strip-parallel morphology; 0 = one per ~128 rows. 1..256 or 0.
  int strips = 0;
  TileNoiseParams noise;
  BlobParams blobs;

  std::vector<std::string> validate() const;
};

enum class RefineMethod {
  kNone,                  // IMU homography only
  kGaussNewton,           // Gauss-Newton image alignment on a coarse, then a fine pyramid level
  kPhaseThenGaussNewton,  // phase correlation at the coarse level first (larger IMU errors)
};

// Image refinement of the IMU registration (detectors/frame_registration.h).
struct RegistrationParams {
  RefineMethod method = RefineMethod::kPhaseThenGaussNewton;
  // The fine alignment runs on the pyramid level (1/2^level) whose width is nearest to this
  // (~300 px: 1/8 of an 8 MP frame); the coarse one `coarse_steps` levels above. 32..8192; 0..4
  int fine_width_px = 320;
  int coarse_steps = 1;
  int max_iterations = 15;        // Gauss-Newton iterations per level; 1..200
  double convergence_px = 0.01;   // stop when an update moves no pixel more than this [level px]
  double robust_k = 3.0;          // residuals beyond k robust sigmas are ignored; 1..20
  double min_correlation = 0.5;   // aligned correlation below this: refinement rejected; -1..1
  // The alignment's own standard error at the frame corners (residual sigma through the inverse
  // normal matrix), in full-resolution px; above this the level is rejected (no texture to
  // align on, e.g. a clear sky). 0.01..100
  double max_uncertainty_px = 0.5;
  // Gradient energy along the weakest direction, above the template noise's, in units of it;
  // below this the level is rejected. 0..1000
  double min_texture_snr = 1.0;
  double min_phase_response = 0.05;  // weaker phase-correlation peaks are ignored; 0..1
  // With a sky mask, alignment uses the sky and this band of terrain below it first [px].
  // 0..10000
  int far_band_px = 40;
  double max_correction_px = 60.0;   // larger refinements (full-res px) are rejected; 0..10000
  // The warp is one translation per block, the block size chosen so that the translation
  // differs from the exact homography by at most this anywhere [px]. 0.01..1
  double max_block_error_px = 0.25;
};

struct DifferencingParams {
  RegistrationParams registration;
  // Min-max difference: the current pixel must be brighter than every pixel of the registered
  // previous frame within this radius (or darker than all of them). Absorbs misregistration and
  // parallax up to the radius. 0..4
  int tolerance_px = 1;
  bool detect_dark = true;
  bool detect_bright = true;
  int flare_margin_px = 3;  // flare masks are grown by this before both frames are filled; 0..100
  // Whether the registration leaves the flare masks' pixels out. Off: the registration sees the
  // same pixels with the lens flare filter on as off (its robust weights drop most of a ghost's
  // pixels, which move against the scene like any moving object), so the filter changes
  // nothing away from its flares. On, the pixels it removes move the registration by a fraction
  // of a pixel, and with it marginal detections far from any flare and the attitude aiding; in
  // exchange the registration is better on a strongly flared frame. What each setting measured
  // on Table I: docs/detectors.md and docs/results.md.
  bool register_outside_flares = false;
  // Noise: sigma per tile from the median of |I - I_prev,registered| (so parallax and texture
  // raise it); threshold = max(min_threshold_dn, k_sigma * sigma). With a sky mask, sky and
  // ground pixels of a tile get separate estimates, and ground thresholds are multiplied by
  // ground_factor. Only tile_px, subsample, k_sigma, min_sigma_dn, min_threshold_dn and
  // min_valid_fraction of TileNoiseParams are used.
  TileNoiseParams noise{128, 4, 6.0, 1.0, 10.0, 0.2};
  double ground_factor = 1.0;  // 1..20
  // Second, response-based estimate: the upper tail of max(bright, dark) per tile
  // (kUpperTail) with this k; a tile's threshold is the larger of the two. Where parallax or
  // texture beyond the tolerance leaves many responding pixels, this raises the threshold;
  // on clean tiles the response is almost all zero and it changes nothing. 0 = off; 1..100
  double response_k_sigma = 8.0;
  // Structure test: a pixel whose registered previous frame already held a grey-level step
  // within the tolerance window (max_r(P) - min_r(P), r = max(1, tolerance_px)) can respond
  // without anything having moved: thin or sharp structure (cloud strips, edges) changes its
  // sampled grey level with sub-pixel motion, and the min-max tolerance cannot absorb that. A
  // blob is kept only if its peak response >= min_structure_ratio x that local range at the
  // peak. A real object that moved onto plain sky has only noise in that window (an object
  // that moved less than r leaves no response at all), so it passes. 0 turns it off; 0..100.
  double min_structure_ratio = 1.0;
  BlobParams blobs;

  std::vector<std::string> validate() const;
};

}  // namespace aotrack::detectors
