#include "ellipsis/render/transient_film.h"

#include <numeric>

namespace ellipsis {

double TransientFilm::total() const { return std::accumulate(m_sum.begin(), m_sum.end(), 0.0); }

}  // namespace ellipsis
