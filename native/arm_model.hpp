// The Pinocchio side of the compiled plant (plant.hpp): the joint collection its models use,
// and the model and data a Plant holds. Only translation units that call Pinocchio's
// algorithms themselves include this header (plant.cpp and those that need an algorithm the
// Plant does not wrap); it makes them compile for about a minute instead of seconds.

#pragma once

#include "pinocchio/multibody.hpp"
#include "plant.hpp"

namespace puma_native {

// The joints of an arm of 1-DOF joints with nq == nv, and only those: every Pinocchio
// algorithm is a visitor over the joint variant, so a short list keeps the compile short.
template <typename Scalar, int Options>
struct ArmJointCollectionTpl {
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 0> JointModelRX;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 1> JointModelRY;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 2> JointModelRZ;
  typedef pinocchio::JointModelRevoluteUnalignedTpl<Scalar, Options> JointModelRevoluteUnaligned;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 0> JointModelPX;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 1> JointModelPY;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 2> JointModelPZ;
  typedef pinocchio::JointModelPrismaticUnalignedTpl<Scalar, Options> JointModelPrismaticUnaligned;
  typedef boost::variant<JointModelRX, JointModelRY, JointModelRZ, JointModelRevoluteUnaligned, JointModelPX,
                         JointModelPY, JointModelPZ, JointModelPrismaticUnaligned>
      JointModelVariant;

  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 0> JointDataRX;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 1> JointDataRY;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 2> JointDataRZ;
  typedef pinocchio::JointDataRevoluteUnalignedTpl<Scalar, Options> JointDataRevoluteUnaligned;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 0> JointDataPX;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 1> JointDataPY;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 2> JointDataPZ;
  typedef pinocchio::JointDataPrismaticUnalignedTpl<Scalar, Options> JointDataPrismaticUnaligned;
  typedef boost::variant<JointDataRX, JointDataRY, JointDataRZ, JointDataRevoluteUnaligned, JointDataPX, JointDataPY,
                         JointDataPZ, JointDataPrismaticUnaligned>
      JointDataVariant;
};

typedef pinocchio::ModelTpl<double, 0, ArmJointCollectionTpl> Model;
typedef pinocchio::DataTpl<double, 0, ArmJointCollectionTpl> Data;
typedef pinocchio::JointModelTpl<double, 0, ArmJointCollectionTpl> JointModel;
typedef ArmJointCollectionTpl<double, 0> Joints;

struct Plant::Pinocchio {
  Model model;
  std::unique_ptr<Data> data;
  Matrix mass;  // symmetric copy of data->M
};

}  // namespace puma_native
