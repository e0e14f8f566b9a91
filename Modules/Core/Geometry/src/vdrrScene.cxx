#include "vdrrScene.h"

namespace vdrr
{

CsgExpression
CsgExpression::Leaf(std::string name)
{
  CsgExpression e;
  e.op = Op::Cylinder;
  e.cylinder = std::move(name);
  return e;
}

CsgExpression
CsgExpression::Make(Op op, std::vector<CsgExpression> args)
{
  CsgExpression e;
  e.op = op;
  e.args = std::move(args);
  return e;
}

std::size_t
Scene::NumberOfCylinders() const
{
  std::size_t n = 0;
  for (const auto & o : objects)
  {
    n += o.cylinders.size();
  }
  return n;
}

const char *
ToString(CsgExpression::Op op)
{
  switch (op)
  {
    case CsgExpression::Op::Cylinder:
      return "cylinder";
    case CsgExpression::Op::Union:
      return "union";
    case CsgExpression::Op::Intersection:
      return "intersection";
    case CsgExpression::Op::Difference:
      return "difference";
  }
  return "?";
}

} // namespace vdrr
