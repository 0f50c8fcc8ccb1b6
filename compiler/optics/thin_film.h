// One layer of a multi-layer coating: a lossless film of this refractive index (constant over λ)
// and physical thickness. Stacks list their layers from the air side to the glass.
#pragma once

namespace polyc::optics {

struct ThinFilm {
  double index = 1.38;
  double thickness_nm = 0.0;
  bool operator==(const ThinFilm&) const = default;
};

} // namespace polyc::optics
