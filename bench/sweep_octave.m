% bench/sweep_octave.m: Octave's margin() loop over the same sweep as
% `jointdyn sweep configs/paper_joint1.yaml --param B --values log:1e-5:10:N`: the paper's joint I,
% G(s) = Kt / (s ((J s + B)(L s + R) + Kt Ke)), at N log-spaced B. Prints "rows seconds".
% Run by bench/sweep_whole_process.sh (needs octave + octave-control; not a jointdyn dependency).
pkg load control
args = argv();
n = str2double(args{1});
J = 1e-3; R = 2.5; L = 4e-3; Kt = 0.1; Ke = 0.1;
B = logspace(-5, 1, n);
gm = zeros(1, n); pm = zeros(1, n); wg = zeros(1, n); wp = zeros(1, n);
t0 = tic;
for k = 1:n
  G = tf(Kt, [J*L, J*R + B(k)*L, B(k)*R + Kt*Ke, 0]);
  [gm(k), pm(k), wg(k), wp(k)] = margin(G);
end
el = toc(t0);
printf("%d %.6f\n", n, el);
