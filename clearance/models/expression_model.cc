#include "clearance/models/expression_model.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include <muParser.h>

namespace clearance::models {

struct ExpressionModel::Entry {
  mu::Parser parser;
  char matrix = 'A';
  int row = 0;
  int col = 0;
  std::string expr;
};

namespace {

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  }
  return true;
}

std::string Where(const std::string& model, char matrix, int i, int j, const std::string& expr) {
  // A hostile expression (20 000 parentheses) is named, not echoed whole.
  const std::string shown = expr.size() <= 120 ? expr : expr.substr(0, 100) + "... (" + std::to_string(expr.size()) + " characters)";
  return "model '" + model + "': " + std::string(1, matrix) + "[" + std::to_string(i) + "][" + std::to_string(j) +
         "] = '" + shown + "'";
}

}  // namespace

ExpressionModel::ExpressionModel(ExpressionModelConfig config) : config_(std::move(config)) {
  const std::string who = "model '" + config_.name + "'";
  const auto& params = config_.parameters;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (!IsIdentifier(params[i].name)) throw std::invalid_argument(who + ": parameters[" + std::to_string(i) + "]: '" + params[i].name + "' is not an identifier");
    for (std::size_t j = 0; j < i; ++j) {
      if (params[j].name == params[i].name) throw std::invalid_argument(who + ": parameter '" + params[i].name + "' defined twice");
    }
    if (!std::isfinite(params[i].nominal)) throw std::invalid_argument(who + ": parameter '" + params[i].name + "': nominal is not finite");
  }
  const int n = static_cast<int>(config_.state_names.size());
  const int m = static_cast<int>(config_.input_names.size());
  if (n == 0) throw std::invalid_argument(who + ": state_names is empty");
  if (m == 0) throw std::invalid_argument(who + ": input_names is empty");
  const bool identity_c = config_.c.empty();
  if (identity_c && !config_.output_names.empty() && config_.output_names != config_.state_names) {
    throw std::invalid_argument(who + ": output_names given without c");
  }
  if (identity_c) config_.output_names = config_.state_names;
  const int p = static_cast<int>(config_.output_names.size());
  const auto check = [&](const std::vector<std::vector<std::string>>& mat, int rows, int cols, const char* what) {
    if (static_cast<int>(mat.size()) != rows) throw std::invalid_argument(who + ": " + what + " must have " + std::to_string(rows) + " rows");
    for (int i = 0; i < rows; ++i) {
      if (static_cast<int>(mat[static_cast<std::size_t>(i)].size()) != cols) {
        throw std::invalid_argument(who + ": " + what + " row " + std::to_string(i) + " must have " + std::to_string(cols) + " entries");
      }
    }
  };
  check(config_.a, n, n, "a");
  check(config_.b, n, m, "b");
  if (!identity_c) check(config_.c, p, n, "c");
  if (!config_.d.empty()) check(config_.d, p, m, "d");

  vars_.assign(params.size(), 0.0);
  for (std::size_t k = 0; k < params.size(); ++k) vars_[k] = params[k].nominal;
  constant_.a = Eigen::MatrixXd::Zero(n, n);
  constant_.b = Eigen::MatrixXd::Zero(n, m);
  constant_.c = identity_c ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n)) : Eigen::MatrixXd(Eigen::MatrixXd::Zero(p, n));
  constant_.d = Eigen::MatrixXd::Zero(p, m);
  const auto compile = [&](const std::vector<std::vector<std::string>>& mat, char tag, Eigen::MatrixXd* out) {
    for (std::size_t i = 0; i < mat.size(); ++i) {
      for (std::size_t j = 0; j < mat[i].size(); ++j) {
        const std::string& expr = mat[i][j];
        auto e = std::make_unique<Entry>();
        e->matrix = tag;
        e->row = static_cast<int>(i);
        e->col = static_cast<int>(j);
        e->expr = expr;
        double value = 0.0;
        try {
          for (std::size_t k = 0; k < params.size(); ++k) e->parser.DefineVar(params[k].name, &vars_[k]);
          e->parser.SetExpr(expr);
          value = e->parser.Eval();  // parses; throws on syntax errors and unknown names
        } catch (const mu::Parser::exception_type& ex) {
          throw std::invalid_argument(Where(config_.name, tag, e->row, e->col, expr) + ": " + ex.GetMsg());
        }
        if (expr.find_first_not_of(" \t") == std::string::npos) {
          throw std::invalid_argument(Where(config_.name, tag, e->row, e->col, expr) + ": empty expression");
        }
        if (e->parser.GetUsedVar().empty()) {
          if (!std::isfinite(value)) throw std::invalid_argument(Where(config_.name, tag, e->row, e->col, expr) + ": value is not finite");
          (*out)(e->row, e->col) = value;
        } else {
          entries_.push_back(std::move(e));
        }
      }
    }
  };
  compile(config_.a, 'A', &constant_.a);
  compile(config_.b, 'B', &constant_.b);
  if (!identity_c) compile(config_.c, 'C', &constant_.c);
  if (!config_.d.empty()) compile(config_.d, 'D', &constant_.d);
  constant_.state_names = config_.state_names;
  constant_.input_names = config_.input_names;
  constant_.output_names = config_.output_names;
  constant_.Validate();
  Linearize(Nominal());  // fails early when the nominal point evaluates to non-finite entries
}

ExpressionModel::~ExpressionModel() = default;

StateSpace ExpressionModel::Linearize(const ParamVector& p) const {
  CheckParams(config_.name, config_.parameters, p);
  StateSpace s = constant_;
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t k = 0; k < vars_.size(); ++k) vars_[k] = p[static_cast<Eigen::Index>(k)];
  for (const auto& e : entries_) {
    double v = 0.0;
    try {
      v = e->parser.Eval();
    } catch (const mu::Parser::exception_type& ex) {
      throw std::invalid_argument(Where(config_.name, e->matrix, e->row, e->col, e->expr) + ": " + ex.GetMsg());
    }
    if (!std::isfinite(v)) throw std::invalid_argument(Where(config_.name, e->matrix, e->row, e->col, e->expr) + ": value is not finite");
    Eigen::MatrixXd& target = e->matrix == 'A' ? s.a : e->matrix == 'B' ? s.b : e->matrix == 'C' ? s.c : s.d;
    target(e->row, e->col) = v;
  }
  return s;
}

}  // namespace clearance::models
