// far/topologyRefiner.cpp: the one-level refiner (far/topologyRefiner.h).
#include "osd_manifold/far/topologyRefiner.h"

#include "osd_manifold/far/error.h"

namespace OsdManifold {
namespace Far {

TopologyRefiner::TopologyRefiner(Sdc::SchemeType type, Sdc::Options options,
                                 std::shared_ptr<internal::SplineData const> data)
    : _schemeType(type), _schemeOptions(options), _isUniform(true), _uniformOptions(0), _adaptiveOptions(0),
      _data(std::move(data)), _level(&_data->GetTopology())
{
}

TopologyRefiner::~TopologyRefiner() {}

int TopologyRefiner::GetMaxValence() const { return _data->GetTopology().maxValence; }

TopologyLevel const &TopologyRefiner::GetLevel(int level) const
{
    if (level != 0)
        Error(FAR_CODING_ERROR,
              "TopologyRefiner::GetLevel(%d): osd_manifold's refiner has one level (level 0, the base mesh)", level);
    return _level;
}

void TopologyRefiner::RefineUniform(UniformOptions options)
{
    _isUniform = true;
    _uniformOptions = options;
}

void TopologyRefiner::RefineAdaptive(AdaptiveOptions options, ConstIndexArray selectedFaces)
{
    (void)selectedFaces;
    _isUniform = false;
    _adaptiveOptions = options;
}

} // namespace Far
} // namespace OsdManifold
