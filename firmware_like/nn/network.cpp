// The configurations built into the library; see network_impl.hpp for the definition.
#include "firmware_like/nn/network_impl.hpp"

namespace bcnav::fw::nn {

template class Network<paper_arch(8)>;
template class Network<paper_arch(12)>;
template class Network<paper_arch(24)>;
template class Network<authors_arch(8)>;
template class Network<authors_arch(12)>;
template class Network<authors_arch(24)>;
template class Network<small_arch(8)>;
template class Network<small_arch(12)>;
template class Network<small_arch(24)>;

}  // namespace bcnav::fw::nn
