#include "pssm/Optimize/OptimizeParameters.h"

#include "pssm/Common/Exceptions.h"
#include "pssm/IO/CovariateFile.h"
#include "pssm/Optimize/DomainRegistry.h"
#include "pssm/Optimize/TimeShapeModels.h"
#include "SurfaceFeatureParameters.h"
#include <Eigen/Geometry>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <type_traits>

namespace pssm {

namespace {
using T = ParamType;

void addIoTags(ParameterTable& t) {
  t.addIgnored("verbosity", T::Int, "Reference log level (0-3). Use the command-line --verbosity instead.");
  t.add("domains_per_shape", T::Int, "1", "Domains (surfaces) per shape; <inputs> lists them shape-major.").range(1, 1000);
  t.addNoDefault("number_of_particles", T::IntList,
                 "Particles per domain, one number per domain of a shape (any count, not only powers of 2).")
      .requiredTag()
      .range(1, 1e7);
  t.addNoDefault("inputs", T::PathList,
                 "Distance transforms (zero level set = surface, physical coordinates), domains_per_shape per shape.")
      .requiredTag()
      .input();
  t.addNoDefault("point_files", T::PathList,
                 "Initial local particles, one file per domain: splitting is skipped (v5.2 semantics).")
      .input();
  t.add("transform_file", T::Path, "", "Initial Procrustes transforms (reference binary transform file).").input();
  t.add("prefix_transform_file", T::Path, "",
        "Prefix transforms (binary transform file), one per domain: world = Procrustes · prefix · local.")
      .input();
  t.add("output_dir", T::Path, "", "Output folder (relative to the parameter file; empty = its folder).");
  t.add("output_transform_file", T::String, "transform",
        "Name (in output_dir) of the binary Procrustes transform file written at the end.");
  t.add("output_points_prefix", T::String, "",
        "v1.4: when set, also write <prefix>.<i>.lpts and <prefix>.<i>.wpts (local/world) per domain.");
  t.add("random_seed", T::Int, "1", "Seed of the split directions (std::mt19937_64).").atLeast(0);
  t.add("mesh_based_attributes", T::Bool, "0",
        "1: the correspondence term measures the attributes use_xyz / use_normals (scaled by attribute_scales) "
        "instead of the positions: one ensemble entropy of the stacked [s * world xyz, s * world unit normal] "
        "per particle (the reference's general entropy; docs/algorithms/normal-entropy.md).");
  t.addNoDefault("use_xyz", T::BoolList,
                 "With mesh_based_attributes: per domain type, world positions are attributes (not given: off, "
                 "v5.2). With use_geodesic_landmark_features alone: 0 leaves the positions out of the correspondence "
                 "for that domain type (not given: in).");
  t.addNoDefault("use_normals", T::BoolList,
                 "With mesh_based_attributes: per domain type, world unit surface normals are attributes (not "
                 "given: off).");
  t.addNoDefault("attributes_per_domain", T::IntList,
                 "With mesh_based_attributes: per domain type, the number of per-vertex scalar attributes (3D): "
                 "values on the vertices of the domain's surface mesh (attribute_files or attribute_point_data), "
                 "interpolated on the triangle a particle lies on, with a surface gradient "
                 "(docs/algorithms/landmark-features.md).")
      .atLeast(0);
  t.addNoDefault("attribute_scales", T::DoubleList,
                 "With mesh_based_attributes: one scale per attribute component, domain type by domain type: 3 for "
                 "xyz (2 in 2D) when use_xyz, then 3 (2) for the normal when use_normals, then attributes_per_domain.")
      .atLeast(0);
  addSurfaceFeatureTags(t);
  t.addIgnored("fids", T::PathList, "Voxel-to-face index maps.");
  t.addIgnored("distribution_plane_id", T::Int, "Distribution cutting plane index.");
  t.addIgnored("distribution_cutting_plane", T::DoubleList, "One plane shared by all shapes (9 numbers).");
  t.addIgnored("output_cutting_plane_file", T::String, "Cutting-plane output file.");
  t.addNoDefault("explanatory_variable", T::DoubleList,
                 "One covariate (age, time) per shape: the optimization phase then minimises the entropy of the "
                 "residuals of a regression on it (shape_model regression, chosen when shape_model is not given).");
  t.add("timepts_per_subject", T::Int, "1",
        "With explanatory_variable: > 1 = shapes come individual-major, this many per subject, and the model is "
        "linear mixed effects (shape_model mixed_effects, chosen when shape_model is not given).")
      .range(1, 1e9);
  t.addNoDefault("covariates_file", T::Path,
                 "Instead of explanatory_variable / timepts_per_subject: the covariates CSV that pssm-analyze reads "
                 "(docs/conventions.md), one row per shape in input order; explanatory_column names the column that "
                 "is the explanatory variable, its optional `subject` column the individual of each shape (an id on "
                 "several rows: linear mixed effects, any number of visits per subject; else regression) and its "
                 "optional `shape` column is checked against the inputs.")
      .input();
  t.addNoDefault("explanatory_column", T::String,
                 "With covariates_file: the name of its numeric column that is the explanatory variable.");
}

void addScheduleTags(ParameterTable& t) {
  t.add("processing_mode", T::Int, "3",
        "Phases: >= 0 initialize; >= 1 or -1 adaptivity; >= 2 or -2 optimize (-1/-2: only that phase).")
      .range(-2, 3);
  t.add("adaptivity_mode", T::Int, "0",
        "0: curvature-scaled entropy; 1: plain entropy (no curvature scaling); 3: same as 0 (constraints always "
        "repel through virtual particles).")
      .range(0, 3);
  t.add("adaptivity_strength", T::Double, "0", "rho of the curvature scaling kappa = 1 + rho (mc - min)/(max - min).")
      .atLeast(0);
  t.add("pairwise_potential_type", T::Int, "0", "0: Gaussian Parzen kernel (the only one implemented).").range(0, 1);
  t.addIgnored("optimizer_type", T::Int, "v5.2 optimizer choice; ParticleSSM always uses adaptive Gauss-Seidel.");
  t.add("optimization_iterations", T::Int, "2000", "Iterations of the optimization phase.").atLeast(0);
  t.add("optimization_iterations_completed", T::Int, "0",
        "Iterations already done: the phase runs the remainder and the regularization decays over it.")
      .atLeast(0);
  t.add("iterations_per_split", T::Int, "1000", "Iterations after each split (and of the adaptivity phase).").atLeast(0);
  t.add("init_criterion", T::Double, "1e-6",
        "Initialization stops early when the relative energy change stays below this for more than 10 iterations.")
      .atLeast(0);
  t.add("opt_criterion", T::Double, "1e-6", "The same for the optimization phase.").atLeast(0);
  t.add("use_shape_statistics_in_init", T::Bool, "0", "Ensemble entropy instead of the mean energy during splitting.");
  t.add("procrustes_interval", T::Int, "3", "Generalized Procrustes every this many iterations (0 = never).").atLeast(0);
  t.add("procrustes_scaling", T::Bool, "1", "Procrustes also removes scale (normalised to the geometric mean).");
  t.add("procrustes_rotation_translation", T::Bool, "1", "v6: Procrustes removes rotation and translation.");
  t.add("split_placement", T::Int, "1",
        "Where a split round puts its new particles. 0: next to its parent, in a direction shared by all shapes "
        "(consensus split). 1: coverage split: each at the surface point of the first shape farthest from every "
        "particle so far, and on the other shapes at the surface point nearest to its aligned image. Not given, "
        "with mesh_based_attributes and use_xyz off for every domain type (no positions in the correspondence): 0.")
      .range(0, 1);
  t.add("initial_alignment", T::Bool, "0",
        "Before the first particle: align every shape's surface to the first shape's (ICP from the centroids and "
        "the principal axes) so that the first particle and the split directions fall on the same anatomy "
        "whatever the pose; used when Procrustes removes rotation and translation, no transform_file or "
        "point_files are given and there are two or more shapes.");
  t.add("relative_weighting", T::Double, "1", "Weight of the correspondence term in the optimization phase.").atLeast(0);
  t.add("initial_relative_weighting", T::Double, "0.05",
        "Weight of the correspondence term during initialization and adaptivity.")
      .atLeast(0);
  t.add("starting_regularization", T::Double, "1000", "Regularization alpha at the first optimization iteration.")
      .atLeast(1e-300);
  t.add("ending_regularization", T::Double, "1", "Regularization alpha at the last optimization iteration (reached).")
      .atLeast(1e-300);
  t.add("recompute_regularization_interval", T::Int, "1", "alpha changes every this many iterations.").atLeast(1);
  t.add("save_init_splits", T::Bool, "1", "Write the particles after every split into output_dir/split<k>_<n>pts/.");
  t.add("checkpointing_interval", T::Int, "50", "Write a checkpoint every this many iterations (0 = never).").atLeast(0);
  t.add("keep_checkpoints", T::Int, "0",
        "1: also keep every checkpoint as output_dir/checkpoint_<iterations so far>.bin (checkpoint.bin is always "
        "the latest).")
      .range(0, 1);
  t.addIgnored("cotan_sigma_factor", T::Double, "Cotangent potential width factor.");
  t.addIgnored("normal_angle", T::Double, "Bad-particle angle (degrees).");
  t.addIgnored("report_bad_particles", T::Bool, "Report particles with flipped normals.");
  t.addIgnored("log_energy", T::Bool, "The energy log CSV is always written.");
  t.addIgnored("use_shape_statistics_after", T::Int, "v6 multiscale particle count.");
  t.add("narrow_band", T::Double, "4",
        "v6: half-width, in voxels of the smallest spacing, of the band around the surface where particles may "
        "be (|distance| < narrow_band * spacing); 0: the whole distance transform.")
      .range(0, 1e6);
  t.add("domain_type", T::String, "image",
        "v6: what the <inputs> are; one of the registered domain types (pssm/Optimize/DomainRegistry.h): "
        "'image' = distance transforms, 'mesh' = triangle meshes. An input whose extension only one type reads "
        "(.nrrd .nhdr .nii .nii.gz .mha .mhd: image; .ply .stl .obj .vtp .off: mesh) is of that type whatever this "
        "says, so image and mesh domains can be mixed; .vtk and other extensions take this type.");
  t.addIgnored("visualizer_enable", T::Bool, "v6 visualizer.");
  t.addIgnored("visualizer_wireframe", T::Bool, "v6 visualizer.");
  t.addIgnored("visualizer_screenshot_directory", T::String, "v6 visualizer.");
  t.addIgnored("write_transform_files", T::Bool, "v6: the transforms are always written.");
  t.addIgnored("python_filename", T::String, "v6 embedded Python hook.");
  t.add("geodesics_enabled", T::Bool, "0",
        "v6: 1: the sampling entropy measures geodesic instead of Euclidean distances between a particle and its "
        "neighbours (dissertation Ch. 5), on image domains (through a surface mesh extracted from the distance "
        "transform) and mesh domains; 3D only (docs/algorithms/geodesic-interactions.md).");
  t.addIgnored("geodesics_cache_size_multiplier", T::Int,
               "v6 geodesic cache budget; ParticleSSM precomputes every vertex pair within geodesic_radius_factor "
               "(no cache).");
  t.add("geodesic_remesh_percent", T::Double, "100",
        "v6: with geodesics_enabled, the geodesic surface mesh is decimated to this percentage of its vertices "
        "(100: the geodesic_vertices_per_particle rule decides).")
      .range(0.1, 100);
  t.addIgnored("mesh_ffc_mode", T::Int, "v6 free-form constraints.");
  t.addIgnored("num_ffcs_per_input", T::IntList, "v6 free-form constraints.");
  t.addIgnored("ffcs", T::PathList, "v6 free-form constraints.");
  t.addIgnored("norm_penalty_weighting", T::Double, "v1.4 normal penalty.");
  t.addIgnored("initial_norm_penalty_weighting", T::Double, "v1.4 normal penalty.");
  t.addIgnored("fixed_scales", T::DoubleList, "ShapeWorksShop fixed scales.");
}

// ParticleSSM's own options: what the reference system hard-codes (or leaves to internal
// constants), open to a user who needs them. Their defaults are the ones every test and
// measurement in docs/ uses.
void addInternalTags(ParameterTable& t) {
  t.add("shape_model", T::String, "mean",
        "Model whose residuals the optimization phase's ensemble entropy measures; a registered name "
        "(pssm/Optimize/ShapeModelRegistry.h): 'mean', 'regression', 'mixed_effects'. Not 'mean': the "
        "optimization ends in the phase 'optimize_<model>' and output_dir gets the model's files "
        "(docs/algorithms/time-models.md).");
  t.add("mixed_effects_iterations", T::Int, "50",
        "mixed_effects: EM iterations per coordinate at every refit (every optimization iteration); the reference "
        "runs a fixed 50 from sigma^2 = 1, D = I. The EM dominates the cost of the mixed-effects phase "
        "(docs/benchmarks.md, 'Time models').")
      .range(1, 1e6);
  t.add("mixed_effects_warm_iterations", T::Int, "5",
        "mixed_effects: > 0: after the first fit (mixed_effects_iterations from sigma^2 = 1, D = I), each refit "
        "runs this many EM iterations from the previous fit's sigma^2 and D, so the EM continues across "
        "optimization iterations towards the ML estimate at a tenth of the cost; 0: every refit starts from "
        "sigma^2 = 1, D = I (the reference). Checkpointed.")
      .range(0, 1e6);
  t.add("mixed_effects_tolerance", T::Double, "0",
        "mixed_effects: > 0 stops a coordinate's EM once one iteration changes sigma^2 by at most this fraction "
        "and every D entry by at most this fraction of sqrt(D_kk D_ll); 0: always mixed_effects_iterations.")
      .range(0, 1);
  t.add("mean_model_iterations", T::Int, "0",
        "With a shape_model other than 'mean': the first this many optimization iterations minimise the entropy of "
        "the total error (mean model, phase 'optimize'), the rest that of the model's residual (phase "
        "'optimize_<model>'), on one regularization schedule. 0: the reference's schedule (the split rounds are "
        "the mean-model stage).")
      .range(0, 1e9);
  t.add("geodesic_radius_factor", T::Double, "2",
        "With geodesics_enabled: the geodesic table holds the vertex pairs within this many times the predicted "
        "kernel support at the final particle count (3 sigma, sigma = 0.6 times the hexagonal spacing "
        "sqrt(2 area / (sqrt(3) particles))), plus two longest edges; a particle whose neighbourhood is wider "
        "(early split rounds) uses Euclidean distances for that update.")
      .range(0.25, 100);
  t.add("geodesic_vertices_per_particle", T::Int, "16",
        "With geodesics_enabled: a geodesic surface mesh with more than this many vertices per final particle is "
        "decimated to about that many (topology-preserving decimation, vtkDecimatePro; at least 2000 vertices); 0: never "
        "decimate. Fewer vertices per particle make the table smaller but move thin features: on a slot as wide as "
        "the particle spacing, 8 let interactions across it back in (docs/algorithms/geodesic-interactions.md).")
      .atLeast(0);
  t.add("geodesic_interpolation", T::String, "trilateration",
        "With geodesics_enabled: the distance between two surface points from the table's vertex pairs: "
        "'trilateration' (a virtual source in each face's plane) or 'two_layer' (the chapter's two-layer "
        "barycentric interpolation).");
  t.add("geodesic_chord_tolerance", T::Double, "1",
        "With geodesics_enabled: a neighbour pair whose table distance g is at most (1 + t) times the chord c (or "
        "shorter) uses the chord; from (1 + 2t) c on the table's geodesic, with a smooth blend between. 1: the table "
        "decides only where the surface path is a detour of 2x or more (gaps, folds); smaller values hand shorter "
        "detours (creases, curved patches) to the table, whose interpolation error on a decimated surface is "
        "several percent: on the coffee beans every value below 1 raised the variance outside the dominant modes "
        "(docs/algorithms/geodesic-interactions.md). 0: the table's distance for every pair.")
      .range(0, 1);
  t.add("geodesic_shortcut_report", T::Bool, "0",
        "1: optimize_summary.json reports, per domain, the neighbour pairs within the final kernel support by "
        "Euclidean distance and, of those, the pairs not within it geodesically (interactions across a gap), also "
        "when geodesics_enabled is 0 (the geodesic table is then built at the end, by the same rules). With "
        "geodesics_enabled the report is always written.");
  t.add("normal_entropy", T::Double, "0",
        "Weight of the surface-normal entropy (dissertation Ch. 5): every phase adds this times the entropy (mean "
        "energy during initialization) of the log maps of each particle's normals at their Frechet mean on the "
        "sphere, a separate term beside the position term; 0: off (docs/algorithms/normal-entropy.md).")
      .range(0, 1e6);
  t.add("normal_entropy_scale", T::Double, "10",
        "Feature units per radian of the normal log maps of normal_entropy (10: a 0.1 rad spread has the variance "
        "1 that ending_regularization 1 floors).")
      .range(1e-6, 1e6);
  t.add("early_stop_patience", T::Int, "10",
        "A phase stops early once init_criterion/opt_criterion held for more than this many consecutive iterations.")
      .range(0, 1e9);
  t.add("procrustes_minimum_points", T::Int, "10",
        "Procrustes alignment waits until every shape has at least this many particles.")
      .range(1, 1e9);
  t.add("procrustes_tolerance", T::Double, "1e-10",
        "Generalized Procrustes stops when the relative decrease of its sum of squares is at most this.")
      .range(0, 1);
  t.add("procrustes_iterations", T::Int, "100",
        "Most generalized Procrustes iterations per alignment (a capped alignment is reported as not converged).")
      .range(1, 1e6);
  t.add("drift_free_initialization", T::Bool, "1",
        "Under the initialization's mean energy, remove the ensemble's collective sliding from the correspondence "
        "gradient (docs/algorithms/optimizer.md, 'Collective drift').");
  t.add("coverage_samples", T::Int, "20000",
        "Surface samples per domain for the coverage split and the coverage figure.")
      .range(10, 1e8);
  t.add("split_offset", T::Double, "1",
        "split_placement 0: distance of a new particle from its parent, in voxels of the smallest spacing.")
      .range(1e-6, 1e3);
  t.add("neighborhood_to_sigma", T::Double, "3", "Neighbourhood radius of a particle, in kernel widths (sigma).")
      .range(0.5, 100);
  t.add("max_radius_factor", T::Double, "1",
        "Largest neighbourhood radius, as a fraction of the domain's largest bounding-box extent.")
      .range(1e-3, 100);
  t.add("flat_cutoff", T::Double, "0.3",
        "Neighbours whose normals differ by more than this (1 - cosine) get a reduced angular weight.")
      .range(0, 2);
  t.add("virtual_particle_weight", T::Double, "1",
        "Weight of the virtual particles that make cutting planes and spheres repel.")
      .range(0, 1e6);
  t.add("sufficient_decrease", T::Bool, "1",
        "Step control: 1 = unit-free steps accepted with an Armijo decrease; 0 = the reference system's rule "
        "(docs/algorithms/optimizer.md, 'Step control').");
  t.add("armijo", T::Double, "0.5", "c of the sufficient-decrease test E(x') - E(x) <= c g.(x' - x).")
      .range(1e-4, 0.99);
  t.add("backtrack_factor", T::Double, "0.5", "Time-step multiplier after a refused step (sufficient_decrease 1).")
      .range(0.01, 0.99);
  t.add("time_step_factor", T::Double, "1.1",
        "Time-step growth after an accepted step (and shrink factor of the reference rule).")
      .range(1.0001, 100);
  t.add("max_step_trials", T::Int, "60", "Trial steps per particle and iteration before it stays.").range(1, 1e6);
  t.add("max_time_step", T::Double, "10", "Ceiling of the dimensionless time step (sufficient_decrease 1).")
      .range(1e-12, 1e12);
  t.add("min_time_step", T::Double, "1e-6", "Floor of the dimensionless time step (sufficient_decrease 1).")
      .range(1e-300, 1e12);
  t.add("density_epsilon", T::Double, "1e-12",
        "epsilon in the particle energy log(epsilon + density): keeps an isolated particle's energy finite.")
      .range(1e-300, 1);
  t.add("sigma_precision", T::Double, "1e-6",
        "The kernel-width Newton iteration stops when sigma changes by less than this fraction.")
      .range(1e-15, 0.5);
  t.add("sigma_newton_iterations", T::Int, "30", "Most Newton iterations of the kernel-width estimate.")
      .range(1, 1e4);
  t.add("min_sigma", T::Double, "1e-4", "Smallest kernel width (physical units).").range(1e-300, 1e12);
  t.add("max_move_factor", T::Double, "0.1",
        "Largest step of a particle in one trial, in kernel widths (divided by the mean curvature scale).")
      .range(1e-6, 10);
  t.add("projection_tolerance", T::Double, "1e-5",
        "Newton projection onto the surface stops when |distance| < this * the smallest spacing.")
      .range(1e-14, 1);
  t.add("projection_iterations", T::Int, "50", "Most Newton iterations of a projection onto the surface.")
      .range(1, 1e4);
  t.add("curvature_smoothing", T::Double, "2",
        "Gaussian sigma, in voxels, of the field whose curvature drives adaptivity (0: the distance transform's own).")
      .range(0, 100);
  t.addNoDefault("first_particle_direction", T::DoubleList,
                 "One direction (D numbers): the first particle goes to the zero-crossing voxel farthest along it. "
                 "Not given: (1, ..., 1)/sqrt(D).");
}

void addConstraintTags(ParameterTable& t) {
  t.addNoDefault("num_planes_per_input", T::IntList, "Cutting planes per input (one count per input).").atLeast(0);
  t.addNoDefault("cutting_planes", T::DoubleList,
                 "9 numbers per plane (points a b c); allowed side: ((b-a)x(c-a))·(x-a) >= 0.");
  t.addNoDefault("spheres_per_domain", T::IntList, "Sphere constraints per input.").atLeast(0);
  t.addNoDefault("sphere_radii", T::DoubleList, "One radius per sphere; negative: particles stay inside.");
  t.addNoDefault("sphere_centers", T::DoubleList, "3 numbers per sphere.");
  t.addNoDefault("fixed_landmarks", T::IntList, "Pairs 'domain particle' that never move.").atLeast(0);
  t.addNoDefault("fixed_domains", T::IntList, "Domains whose particles never move (need point_files).").atLeast(0);
}

// The explanatory variable and subjects of <covariates_file> / <explanatory_column>, checked
// against the inputs (one row per shape, names, contradicting rows, the column). ParseError.
ExplanatoryColumn covariatesTimeModel(const Parameters& p) {
  const CovariateTable table = readCovariateCsv(p.getPath("covariates_file"));
  const auto inputs = p.getPathList("inputs");
  const size_t dps = size_t(p.getInt("domains_per_shape"));
  std::vector<std::string> first;
  for (size_t i = 0; i + dps <= inputs.size(); i += dps) first.push_back(inputs[i]);
  checkCovariateRows(table, first);
  ExplanatoryColumn e = explanatoryColumn(table, p.getString("explanatory_column"));
  if (p.given("shape_model") && p.getString("shape_model") == "mixed_effects" && e.subjects.empty())
    throw ParseError(table.path, table.headerLine, "subject",
                     "<shape_model> mixed_effects needs a `subject` column (the individual of each shape)");
  return e;
}

void checkCovariates(const Parameters& p, std::vector<ParseIssue>& out) {
  if (p.given("explanatory_column") && !p.given("covariates_file"))
    out.push_back(p.issue("explanatory_column", "<explanatory_column> is given but <covariates_file> is not"));
  if (!p.given("covariates_file")) return;
  bool usable = true;
  if (!p.given("explanatory_column")) {
    out.push_back(p.issue("covariates_file",
                          "<covariates_file> needs <explanatory_column> (the name of the column that is the "
                          "explanatory variable)"));
    usable = false;
  }
  if (p.has("explanatory_variable")) {
    out.push_back(p.issue("explanatory_variable",
                          "both <explanatory_variable> and <covariates_file> give the explanatory variable: use one"));
    usable = false;
  }
  if (p.given("timepts_per_subject")) {
    out.push_back(p.issue("timepts_per_subject",
                          "<timepts_per_subject> with <covariates_file>: the subjects come from the file's `subject` "
                          "column; leave timepts_per_subject out"));
    usable = false;
  }
  if (!usable || !std::filesystem::is_regular_file(p.getPath("covariates_file"))) return;  // (reported as an input)
  try {
    covariatesTimeModel(p);
  } catch (const ParseError& e) {
    out.insert(out.end(), e.issues().begin(), e.issues().end());
  } catch (const IOError& e) {
    out.push_back(p.issue("covariates_file", e.what()));
  }
}

size_t listSize(const Parameters& p, const std::string& key) {
  if (!p.has(key)) return 0;
  const auto* s = p.table().find(key);
  if (s->type == T::IntList) return p.getIntList(key).size();
  if (s->type == T::DoubleList) return p.getDoubleList(key).size();
  return p.getPathList(key).size();
}

long sumOf(const Parameters& p, const std::string& key) {
  if (!p.has(key)) return 0;
  auto v = p.getIntList(key);
  return std::accumulate(v.begin(), v.end(), 0L);
}

// mesh_based_attributes: the per-domain lists have domains_per_shape entries and attribute_scales
// one number per attribute component (3 per xyz and normal, or 2 per in a 2D run).
// Per domain type: how many D-vectors (xyz, normal) are attributes.
std::vector<int> attributeCounts(const Parameters& p, size_t dps) {
  std::vector<int> c(dps, 0);
  for (const char* key : {"use_xyz", "use_normals"})
    if (p.has(key)) {
      const auto v = p.getBoolList(key);
      for (size_t d = 0; d < dps && d < v.size(); ++d) c[d] += v[d] ? 1 : 0;
    }
  return c;
}

void checkAttributes(const Parameters& p, size_t dps, std::vector<ParseIssue>& out) {
  for (const char* key : {"use_xyz", "use_normals", "attributes_per_domain"})
    if (p.has(key) && listSize(p, key) != dps)
      out.push_back(p.issue(key, std::string("<") + key + "> has " + std::to_string(listSize(p, key)) +
                                     " entries but <domains_per_shape> is " + std::to_string(dps)));
  if (!out.empty()) return;
  const std::vector<int> counts = attributeCounts(p, dps);
  const long vectors = std::accumulate(counts.begin(), counts.end(), 0L);
  const long scalars = sumOf(p, "attributes_per_domain");
  if (vectors == 0 && scalars == 0) {
    out.push_back(p.issue("mesh_based_attributes", "<mesh_based_attributes> 1 but no attribute is on (<use_xyz>, "
                                                   "<use_normals>, <attributes_per_domain>)"));
    return;
  }
  const long n = long(listSize(p, "attribute_scales"));
  if (n != 3 * vectors + scalars && (scalars > 0 || n != 2 * vectors))
    out.push_back(p.issue(p.has("attribute_scales") ? "attribute_scales" : "mesh_based_attributes",
                          "<attribute_scales> has " + std::to_string(n) + " numbers; the attributes need " +
                              std::to_string(3 * vectors + scalars) +
                              (scalars > 0 ? std::string() : " (" + std::to_string(2 * vectors) + " in 2D)") +
                              ": per domain type 3 (2) for use_xyz, then 3 (2) for use_normals, then one per "
                              "attributes_per_domain"));
}

void checkLists(const Parameters& p, std::vector<ParseIssue>& out) {
  const size_t dps = size_t(p.getInt("domains_per_shape"));
  const size_t nIn = listSize(p, "inputs");
  if (p.has("number_of_particles") && listSize(p, "number_of_particles") != dps)
    out.push_back(p.issue("number_of_particles", "<number_of_particles> has " +
                                                     std::to_string(listSize(p, "number_of_particles")) +
                                                     " entries but <domains_per_shape> is " + std::to_string(dps)));
  if (nIn % dps != 0)
    out.push_back(p.issue("inputs", "<inputs> has " + std::to_string(nIn) + " files, not a multiple of " +
                                        "<domains_per_shape> " + std::to_string(dps)));
  if (nIn / dps < 1) out.push_back(p.issue("inputs", "<inputs> names no shape"));
  if (p.has("point_files") && listSize(p, "point_files") != nIn)
    out.push_back(p.issue("point_files", "<point_files> has " + std::to_string(listSize(p, "point_files")) +
                                             " files but <inputs> has " + std::to_string(nIn)));
  if (p.given("num_planes_per_input") || p.given("cutting_planes")) {
    if (listSize(p, "num_planes_per_input") != nIn)
      out.push_back(p.issue("num_planes_per_input", "<num_planes_per_input> needs one count per input (" +
                                                        std::to_string(nIn) + ")"));
    else if (listSize(p, "cutting_planes") != size_t(9 * sumOf(p, "num_planes_per_input")))
      out.push_back(p.issue("cutting_planes", "<cutting_planes> has " + std::to_string(listSize(p, "cutting_planes")) +
                                                  " numbers; 9 per plane are needed (" +
                                                  std::to_string(9 * sumOf(p, "num_planes_per_input")) + ")"));
  }
  if (p.given("spheres_per_domain") || p.given("sphere_radii") || p.given("sphere_centers")) {
    const long n = sumOf(p, "spheres_per_domain");
    if (listSize(p, "spheres_per_domain") != nIn)
      out.push_back(p.issue("spheres_per_domain", "<spheres_per_domain> needs one count per input (" +
                                                      std::to_string(nIn) + ")"));
    else if (listSize(p, "sphere_radii") != size_t(n))
      out.push_back(p.issue("sphere_radii", "<sphere_radii> has " + std::to_string(listSize(p, "sphere_radii")) +
                                                " numbers; one per sphere is needed (" + std::to_string(n) + ")"));
    else if (listSize(p, "sphere_centers") != size_t(3 * n))
      out.push_back(p.issue("sphere_centers", "<sphere_centers> has " + std::to_string(listSize(p, "sphere_centers")) +
                                                  " numbers; 3 per sphere are needed (" + std::to_string(3 * n) + ")"));
    else
      for (double r : p.getDoubleList("sphere_radii"))
        if (r == 0.0) out.push_back(p.issue("sphere_radii", "<sphere_radii>: a radius of 0 has no inside or outside"));
  }
  if (p.has("explanatory_variable") && nIn % dps == 0 && listSize(p, "explanatory_variable") != nIn / dps)
    out.push_back(p.issue("explanatory_variable", "<explanatory_variable> has " +
                                                      std::to_string(listSize(p, "explanatory_variable")) +
                                                      " values but there are " + std::to_string(nIn / dps) + " shapes"));
  if (p.given("timepts_per_subject") && nIn % dps == 0 && (nIn / dps) % size_t(p.getInt("timepts_per_subject")) != 0)
    out.push_back(p.issue("timepts_per_subject", "<timepts_per_subject> " + std::to_string(p.getInt("timepts_per_subject")) +
                                                     " does not divide the " + std::to_string(nIn / dps) + " shapes"));
  if (p.getBool("mesh_based_attributes")) checkAttributes(p, dps, out);
  if (p.has("fixed_landmarks")) {
    auto v = p.getIntList("fixed_landmarks");
    if (v.size() % 2) out.push_back(p.issue("fixed_landmarks", "<fixed_landmarks> needs pairs 'domain particle'"));
    for (size_t i = 0; i + 1 < v.size(); i += 2)
      if (size_t(v[i]) >= nIn)
        out.push_back(p.issue("fixed_landmarks", "<fixed_landmarks>: domain " + std::to_string(v[i]) +
                                                     " does not exist (" + std::to_string(nIn) + " inputs)"));
  }
  if (p.has("fixed_domains")) {
    for (int d : p.getIntList("fixed_domains"))
      if (size_t(d) >= nIn)
        out.push_back(p.issue("fixed_domains", "<fixed_domains>: domain " + std::to_string(d) + " does not exist (" +
                                                   std::to_string(nIn) + " inputs)"));
    if (!p.has("point_files"))
      out.push_back(p.issue("fixed_domains", "<fixed_domains> needs <point_files> (fixed particles must come from files)"));
  }
}

void checkValues(const Parameters& p, std::vector<ParseIssue>& out) {
  if (p.getInt("pairwise_potential_type") == 1)
    out.push_back(p.issue("pairwise_potential_type",
                          "<pairwise_potential_type> 1 (modified cotangent) is not implemented; use 0 (Gaussian)"));
  if (!findDomainType(p.getString("domain_type")))
    out.push_back(p.issue("domain_type", "<domain_type> '" + p.getString("domain_type") +
                                             "' is not a domain type (known: " + domainTypeNames() + ")"));
  bool knownModel = false;
  if (p.getString("geodesic_interpolation") != "trilateration" && p.getString("geodesic_interpolation") != "two_layer")
    out.push_back(p.issue("geodesic_interpolation", "<geodesic_interpolation> '" + p.getString("geodesic_interpolation") +
                                                        "' is not one of: trilateration, two_layer"));
  for (const auto& m : shapeModelTypes()) knownModel = knownModel || m.name == p.getString("shape_model");
  if (!knownModel)
    out.push_back(p.issue("shape_model", "<shape_model> '" + p.getString("shape_model") +
                                             "' is not a shape model (known: " + shapeModelNames() + ")"));
  if (p.has("first_particle_direction")) {
    double n2 = 0;
    for (double v : p.getDoubleList("first_particle_direction")) n2 += v * v;
    if (!(n2 > 0))
      out.push_back(p.issue("first_particle_direction", "<first_particle_direction> must not be the zero vector"));
  }
  if (p.getInt("adaptivity_mode") == 2)
    out.push_back(p.issue("adaptivity_mode", "<adaptivity_mode> 2 (qualifier) is not implemented; use 0, 1 or 3"));
  if (p.getDouble("min_time_step") > p.getDouble("max_time_step"))
    out.push_back(p.issue("min_time_step", "<min_time_step> " + formatDouble(p.getDouble("min_time_step")) +
                                               " exceeds <max_time_step> " + formatDouble(p.getDouble("max_time_step"))));
  if (p.getInt("optimization_iterations_completed") > p.getInt("optimization_iterations"))
    out.push_back(p.issue("optimization_iterations_completed",
                          "<optimization_iterations_completed> exceeds <optimization_iterations>"));
}

ParameterTable buildTable() {
  ParameterTable t("optimize",
                   "Correspondence optimization (pssm-initialize, pssm-optimize). The reference system's v5.2 tags "
                   "and defaults; v6 and v1.4 tags are accepted with the same meaning.");
  addIoTags(t);
  addScheduleTags(t);
  addConstraintTags(t);
  addInternalTags(t);
  t.addCheck(checkLists);
  t.addCheck(checkValues);
  t.addCheck(checkCovariates);
  t.addCheck(checkSurfaceFeatures);
  return t;
}

Vector3 vec3(const std::vector<double>& v, size_t at) { return Vector3(v[at], v[at + 1], v[at + 2]); }
}  // namespace

const ParameterTable& optimizeParameterTable() {
  static const ParameterTable table = buildTable();
  return table;
}

OptimizeSettings optimizeSettingsFrom(const Parameters& p) {
  OptimizeSettings s;
  s.parameterFile = p.file();
  s.inputs = p.getPathList("inputs");
  if (p.has("point_files")) s.pointFiles = p.getPathList("point_files");
  s.domainsPerShape = p.getInt("domains_per_shape");
  s.transformFile = p.getPath("transform_file");
  s.prefixTransformFile = p.getPath("prefix_transform_file");
  s.outputDir = p.getPath("output_dir");
  if (s.outputDir.empty()) s.outputDir = p.baseDir().empty() ? std::string(".") : p.baseDir();
  s.outputTransformFile = p.getString("output_transform_file");
  s.outputPointsPrefix = p.getString("output_points_prefix");
  s.saveInitSplits = p.getBool("save_init_splits");
  s.checkpointingInterval = p.getInt("checkpointing_interval");
  s.keepCheckpoints = p.getInt("keep_checkpoints");
  s.domainType = p.getString("domain_type");
  ImplicitDomainOptions& im = s.implicitDomain;
  im.narrowBand = p.getDouble("narrow_band");
  im.projectionTolerance = p.getDouble("projection_tolerance");
  im.maxNewtonIterations = p.getInt("projection_iterations");
  im.curvatureSmoothing = p.getDouble("curvature_smoothing");
  if (p.has("first_particle_direction")) im.firstParticleDirection = p.getDoubleList("first_particle_direction");
  ScheduleOptions& o = s.schedule;
  o.numberOfParticles = p.getIntList("number_of_particles");
  o.processingMode = p.getInt("processing_mode");
  o.adaptivityMode = p.getInt("adaptivity_mode");
  o.adaptivityStrength = p.getDouble("adaptivity_strength");
  o.optimizationIterations = p.getInt("optimization_iterations");
  o.optimizationIterationsCompleted = p.getInt("optimization_iterations_completed");
  o.iterationsPerSplit = p.getInt("iterations_per_split");
  o.initCriterion = p.getDouble("init_criterion");
  o.optCriterion = p.getDouble("opt_criterion");
  o.earlyStopPatience = p.getInt("early_stop_patience");
  o.useShapeStatisticsInInit = p.getBool("use_shape_statistics_in_init");
  o.procrustesInterval = p.getInt("procrustes_interval");
  o.procrustesScaling = p.getBool("procrustes_scaling");
  o.procrustesRotationTranslation = p.getBool("procrustes_rotation_translation");
  o.procrustesMinimumPoints = p.getInt("procrustes_minimum_points");
  o.procrustesTolerance = p.getDouble("procrustes_tolerance");
  o.procrustesIterations = p.getInt("procrustes_iterations");
  o.initialAlignment = p.getBool("initial_alignment");
  o.splitPlacement = p.getInt("split_placement");
  o.splitOffset = p.getDouble("split_offset");
  o.relativeWeighting = p.getDouble("relative_weighting");
  o.initialRelativeWeighting = p.getDouble("initial_relative_weighting");
  o.startingRegularization = p.getDouble("starting_regularization");
  o.endingRegularization = p.getDouble("ending_regularization");
  o.recomputeRegularizationInterval = p.getInt("recompute_regularization_interval");
  o.driftFreeInitialization = p.getBool("drift_free_initialization");
  o.randomSeed = static_cast<unsigned long long>(p.getInt("random_seed"));
  o.coverageSamples = p.getInt("coverage_samples");
  o.shapeModel = p.getString("shape_model");
  o.meanModelIterations = p.getInt("mean_model_iterations");
  o.shapeModelInput.mixedEffectsIterations = p.getInt("mixed_effects_iterations");
  o.shapeModelInput.mixedEffectsTolerance = p.getDouble("mixed_effects_tolerance");
  o.shapeModelInput.mixedEffectsWarmIterations = p.getInt("mixed_effects_warm_iterations");
  s.geodesics.enabled = p.getBool("geodesics_enabled");
  s.geodesics.remeshPercent = p.getDouble("geodesic_remesh_percent");
  s.geodesics.radiusFactor = p.getDouble("geodesic_radius_factor");
  s.geodesics.verticesPerParticle = p.getInt("geodesic_vertices_per_particle");
  s.geodesics.interpolation = p.getString("geodesic_interpolation");
  s.geodesics.shortcutReport = p.getBool("geodesic_shortcut_report");
  s.geodesics.chordTolerance = p.getDouble("geodesic_chord_tolerance");
  o.normalEntropy = p.getDouble("normal_entropy");
  o.normalEntropyScale = p.getDouble("normal_entropy_scale");
  if (p.given("covariates_file")) {
    // the same resolution as explanatory_variable / timepts_per_subject, from the file's columns
    const ExplanatoryColumn e = covariatesTimeModel(p);
    o.shapeModelInput.explanatory = e.values;
    if (!p.given("shape_model")) o.shapeModel = e.repeatedSubjects ? "mixed_effects" : "regression";
    if (o.shapeModel == "mixed_effects") o.shapeModelInput.subjects = e.subjects;
  } else if (p.has("explanatory_variable")) {
    o.shapeModelInput.explanatory = p.getDoubleList("explanatory_variable");
    const int tps = p.getInt("timepts_per_subject");
    if (!p.given("shape_model")) o.shapeModel = tps > 1 ? "mixed_effects" : "regression";
    if (tps > 1 || o.shapeModel == "mixed_effects")
      o.shapeModelInput.subjects =
          subjectsFromTimepointsPerSubject(int(o.shapeModelInput.explanatory.size()), std::max(tps, 1));
  }
  OptimizerOptions& oo = o.optimizer;
  oo.neighborhoodToSigma = p.getDouble("neighborhood_to_sigma");
  oo.maxRadiusFactor = p.getDouble("max_radius_factor");
  oo.flatCutoff = p.getDouble("flat_cutoff");
  oo.virtualParticleWeight = p.getDouble("virtual_particle_weight");
  oo.timeStepFactor = p.getDouble("time_step_factor");
  oo.maxStepTrials = p.getInt("max_step_trials");
  oo.sufficientDecrease = p.getBool("sufficient_decrease");
  oo.armijo = p.getDouble("armijo");
  oo.backtrackFactor = p.getDouble("backtrack_factor");
  oo.maxTimeStep = p.getDouble("max_time_step");
  oo.minTimeStep = p.getDouble("min_time_step");
  SurfaceEntropyOptions& so = oo.sampling;
  so.densityEpsilon = p.getDouble("density_epsilon");
  so.sigmaPrecision = p.getDouble("sigma_precision");
  so.maxNewtonIterations = p.getInt("sigma_newton_iterations");
  so.minSigma = p.getDouble("min_sigma");
  so.maxMoveFactor = p.getDouble("max_move_factor");

  const size_t nIn = s.inputs.size();
  s.planes.assign(nIn, {});
  s.spheres.assign(nIn, {});
  if (p.has("num_planes_per_input")) {
    auto counts = p.getIntList("num_planes_per_input");
    auto v = p.getDoubleList("cutting_planes");
    size_t at = 0;
    for (size_t d = 0; d < nIn; ++d)
      for (int k = 0; k < counts[d]; ++k, at += 9) {
        Vector3 a = vec3(v, at), b = vec3(v, at + 3), c = vec3(v, at + 6);
        Vector3 n = (b - a).cross(c - a);
        if (n.norm() == 0.0)
          throw ParseError({p.issue("cutting_planes", "<cutting_planes>: plane " + std::to_string(at / 9) +
                                                          " has collinear points")});
        s.planes[d].push_back({a, n.normalized()});
      }
  }
  if (p.has("spheres_per_domain")) {
    auto counts = p.getIntList("spheres_per_domain");
    auto r = p.getDoubleList("sphere_radii");
    auto c = p.getDoubleList("sphere_centers");
    size_t at = 0;
    for (size_t d = 0; d < nIn; ++d)
      for (int k = 0; k < counts[d]; ++k, ++at) s.spheres[d].push_back({vec3(c, 3 * at), r[at]});
  }
  if (p.has("fixed_landmarks")) {
    auto v = p.getIntList("fixed_landmarks");
    for (size_t i = 0; i + 1 < v.size(); i += 2) s.fixedLandmarks.emplace_back(v[i], v[i + 1]);
  }
  if (p.has("fixed_domains")) s.fixedDomains = p.getIntList("fixed_domains");
  s.meshBasedAttributes = p.getBool("mesh_based_attributes");
  s.surfaceFeatures = surfaceFeatureSettingsFrom(p);
  if (p.has("use_xyz")) s.useXyz = p.getBoolList("use_xyz");
  if (p.has("use_normals")) s.useNormals = p.getBoolList("use_normals");
  if (p.has("attributes_per_domain")) s.attributesPerDomain = p.getIntList("attributes_per_domain");
  if (p.has("attribute_scales")) s.attributeScales = p.getDoubleList("attribute_scales");
  // The coverage split maps a new particle between shapes by position (the world image's nearest
  // surface point); when the correspondence term measures no positions (mesh_based_attributes
  // with use_xyz off for every domain type) that mapping is not what correspondence means, so an
  // unset split_placement is the consensus split there (the reference's use_normals case).
  const bool anyXyz = std::find(s.useXyz.begin(), s.useXyz.end(), true) != s.useXyz.end();
  if (s.meshBasedAttributes && !anyXyz && !p.given("split_placement")) o.splitPlacement = 0;
  if (s.surfaceFeatures.landmarks && p.has("use_xyz") && !anyXyz && !p.given("split_placement")) o.splitPlacement = 0;
  return s;
}

}  // namespace pssm
