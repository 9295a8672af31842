#include "cgrasp/motion/planner_registry.hpp"

#include <array>
#include <functional>

#include <ompl/geometric/planners/cforest/CForest.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/rrt/pRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sbl/pSBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

namespace cgrasp::motion {
namespace {

namespace og = ompl::geometric;
using Factory = ompl::base::PlannerPtr (*)(const ompl::base::SpaceInformationPtr&, bool);

struct Entry {
  std::string_view name;
  Factory make;
};

// The planner with its progress properties removed (planner_registry.hpp says why).
template <typename P>
class WithoutProgress final : public P {
 public:
  explicit WithoutProgress(const ompl::base::SpaceInformationPtr& si) : P(si) {
    this->plannerProgressProperties_.clear();
  }
};

template <typename P>
ompl::base::PlannerPtr make(const ompl::base::SpaceInformationPtr& si, bool progress_properties) {
  if (progress_properties) return std::make_shared<P>(si);
  return std::make_shared<WithoutProgress<P>>(si);
}

constexpr std::array kPlanners = {
    Entry{"BiTRRT", make<og::BiTRRT>},
    Entry{"RRTConnect", make<og::RRTConnect>},
    Entry{"RRT", make<og::RRT>},
    Entry{"RRTstar", make<og::RRTstar>},
    Entry{"TRRT", make<og::TRRT>},
    Entry{"LBTRRT", make<og::LBTRRT>},
    Entry{"LazyRRT", make<og::LazyRRT>},
    Entry{"InformedRRTstar", make<og::InformedRRTstar>},
    Entry{"SORRTstar", make<og::SORRTstar>},
    Entry{"RRTXstatic", make<og::RRTXstatic>},
    Entry{"RRTsharp", make<og::RRTsharp>},
    Entry{"pRRT", make<og::pRRT>},
    Entry{"EST", make<og::EST>},
    Entry{"BiEST", make<og::BiEST>},
    Entry{"ProjEST", make<og::ProjEST>},
    Entry{"KPIECE1", make<og::KPIECE1>},
    Entry{"BKPIECE1", make<og::BKPIECE1>},
    Entry{"LBKPIECE1", make<og::LBKPIECE1>},
    Entry{"SBL", make<og::SBL>},
    Entry{"pSBL", make<og::pSBL>},
    Entry{"STRIDE", make<og::STRIDE>},
    Entry{"PDST", make<og::PDST>},
    Entry{"PRM", make<og::PRM>},
    Entry{"PRMstar", make<og::PRMstar>},
    Entry{"LazyPRM", make<og::LazyPRM>},
    Entry{"LazyPRMstar", make<og::LazyPRMstar>},
    Entry{"SPARS", make<og::SPARS>},
    Entry{"SPARStwo", make<og::SPARStwo>},
    Entry{"FMT", make<og::FMT>},
    Entry{"BFMT", make<og::BFMT>},
    Entry{"BITstar", make<og::BITstar>},
    Entry{"ABITstar", make<og::ABITstar>},
    Entry{"SST", make<og::SST>},
    Entry{"RLRT", make<og::RLRT>},
    Entry{"BiRLRT", make<og::BiRLRT>},
    Entry{"CForest", make<og::CForest>},
};

constexpr std::array<std::string_view, kPlanners.size()> kNames = [] {
  std::array<std::string_view, kPlanners.size()> names{};
  for (std::size_t i = 0; i < kPlanners.size(); ++i) names[i] = kPlanners[i].name;
  return names;
}();

// moveit_planners_ompl's planner list (SBL ... SPARStwo), by OMPL class name.
constexpr std::array<std::string_view, 23> kMoveItNames = {
    "SBL",    "EST",   "LBKPIECE1", "BKPIECE1", "KPIECE1",     "RRT",   "RRTConnect", "RRTstar",
    "TRRT",   "PRM",   "PRMstar",   "FMT",      "BFMT",        "PDST",  "STRIDE",     "BiTRRT",
    "LBTRRT", "BiEST", "ProjEST",   "LazyPRM",  "LazyPRMstar", "SPARS", "SPARStwo"};

}  // namespace

std::span<const std::string_view> geometric_planner_names() noexcept { return kNames; }
std::span<const std::string_view> moveit_planner_names() noexcept { return kMoveItNames; }

lib::Result<ompl::base::PlannerPtr> make_planner(std::string_view name, const ompl::base::SpaceInformationPtr& si,
                                                 bool progress_properties) {
  for (const Entry& e : kPlanners) {
    if (e.name == name) return e.make(si, progress_properties);
  }
  return lib::make_error(lib::ErrorCode::kNotFound, "planner '%.*s' is not an OMPL 1.5.2 geometric planner here",
                         static_cast<int>(name.size()), name.data());
}

}  // namespace cgrasp::motion
