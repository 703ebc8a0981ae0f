% check_sample.m - Octave reads the writer's sample document (export_sample.h) from its .m, .mat and CSV, exactly.
% Run: octave-cli --no-gui --quiet --norc check_sample.m DIR; exits 1 naming each mismatch.
1;
function r = same(a, b)
  % exact equality, -0 apart from 0, NaN equal to NaN
  r = isequal(size(a), size(b)) && all((a(:) == b(:) & signbit(a(:)) == signbit(b(:))) | ...
                                         (isnan(a(:)) & isnan(b(:))));
end
function fails = expect(fails, ok, what)
  if ~ok
    fprintf(2, 'check_sample.m: FAILED: %s\n', what);
    fails = fails + 1;
  end
end
function fails = check_vars(fails, s, where)
  M = [1/3, -0, 4.9406564584124654e-324; 1e308, -2.5e-300, pi];
  fails = expect(fails, same(s.M, M), [where ': M exact']);
  fails = expect(fails, isequal(s.M_row_names, {'u'; 'L''_beta'}), [where ': M_row_names']);
  fails = expect(fails, isequal(s.M_col_names, {'a,b'; 'q"x'; '#c'}), [where ': M_col_names']);
  fails = expect(fails, isequal(s.M_row_units{1}, 'ft/s') && isempty(s.M_row_units{2}), ...
                 [where ': M_row_units']);
  fails = expect(fails, isequal(s.M_col_units(1:2), {'1/s'; 'rad'}), [where ': M_col_units']);
  fails = expect(fails, strcmp(s.M_description, 'test matrix, with a comma'), [where ': M_description']);
  fails = expect(fails, same(s.V, [0.1; 0.2; 0.1 + 0.2]), [where ': V exact']);
  fails = expect(fails, ~isfield(s, 'V_row_names') && ~isfield(s, 'V_description'), ...
                 [where ': V has no row names, no description']);
  fails = expect(fails, isequal(s.V_col_names, {'t'}) && isequal(s.V_col_units, {'s'}), [where ': V names']);
  fails = expect(fails, isequal(size(s.E), [0 2]), [where ': E is 0 x 2']);
  fails = expect(fails, same(s.N, [NaN, -Inf, 7]), [where ': N non-finite']);
  fails = expect(fails, same(s.A, [0 1; -4 -0.4]) && same(s.B, [0; 1]) && same(s.C, [1 0]) && ...
                 same(s.D, 0), [where ': A B C D']);
  fails = expect(fails, strcmp(s.aerolin_model, 'sample') && strcmp(s.aerolin_kind, 'test'), ...
                 [where ': aerolin_model, aerolin_kind']);
end

args = argv();
dir = args{1};
fails = 0;

% the script, in a function's workspace of its own: every variable it defines
function s = run_script(file)
  run(file);
  clear file;
  w = who();
  s = struct();
  for k = 1:numel(w)
    s.(w{k}) = eval(w{k});
  end
end
s = run_script(fullfile(dir, 'sample.m'));
fails = check_vars(fails, s, '.m');
fails = expect(fails, isfield(s, 'sys') && isa(s.sys, 'ss'), '.m builds sys = ss(A, B, C, D)');
if isfield(s, 'sys')
  fails = expect(fails, isequal(s.sys.stname, {'pos'; 'vel'}) && isequal(s.sys.inname, {'force'}) && ...
                 isequal(s.sys.outname, {'y_pos'}), 'ss names from A_row_names, B_col_names, C_row_names');
  [y, t] = step(s.sys, 30);
  % x'' + 0.4 x' + 4 x = 1: the step settles at 1/4
  fails = expect(fails, abs(y(end) - 0.25) < 1e-3, sprintf('step settles at 1/4 (%g)', y(end)));
end

m = load(fullfile(dir, 'sample.mat'));
fails = check_vars(fails, m, '.mat');
fails = expect(fails, isequal(sort(fieldnames(m)), sort(setdiff(fieldnames(s), {'sys'}))), ...
               '.mat and .m define the same variables');

% CSV: the comment line's dlmread range picks each matrix
csv = fullfile(dir, 'sample.csv');
fails = expect(fails, same(dlmread(csv, ',', [3 1 4 3]), s.M), 'CSV M via dlmread range');
fails = expect(fails, same(dlmread(csv, ',', [8 0 10 0]), s.V), 'CSV V via dlmread range');
fails = expect(fails, same(dlmread(csv, ',', [17 0 17 2]), s.N), 'CSV N via dlmread range (NaN, -Inf)');

j = jsondecode(fileread(fullfile(dir, 'sample.json')));
% jsondecode (RapidJSON) reads -0 as 0 (docs/exports.md): equal values, the sign of zero aside
fails = expect(fails, isequal(j.tables.M.data, s.M), 'JSON M exact through jsondecode');
fails = expect(fails, isequal(j.tables.M.row_names, s.M_row_names), 'JSON row names through jsondecode');
if fails
  exit(1);
end
disp('check_sample.m: all passed');
