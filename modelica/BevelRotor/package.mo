within ;
package BevelRotor "Linear models of spiral-bevel-geared rotor-bearing trains (MSL-free)"
  extends BevelRotor.Icons.Package;

  package SI "SI quantity types used by BevelRotor (own declarations; no Modelica Standard Library)"
    extends BevelRotor.Icons.Package;
    type Time = Real(final quantity = "Time", final unit = "s");
    type Length = Real(final quantity = "Length", final unit = "m");
    type Position = Length;
    type Velocity = Real(final quantity = "Velocity", final unit = "m/s");
    type Force = Real(final quantity = "Force", final unit = "N");
    type Angle = Real(final quantity = "Angle", final unit = "rad", displayUnit = "deg");
    type AngularVelocity = Real(final quantity = "AngularVelocity", final unit = "rad/s");
    type AngularAcceleration = Real(final quantity = "AngularAcceleration", final unit = "rad/s2");
    type AngularFrequency = Real(final quantity = "AngularFrequency", final unit = "rad/s");
    type Torque = Real(final quantity = "Torque", final unit = "N.m");
    type MomentOfInertia = Real(final quantity = "MomentOfInertia", final unit = "kg.m2");
    type TranslationalSpringConstant = Real(final quantity = "TranslationalSpringConstant", final unit = "N/m");
    type RotationalSpringConstant = Real(final quantity = "RotationalSpringConstant", final unit = "N.m/rad");
    type TranslationalDampingConstant = Real(final quantity = "TranslationalDampingConstant", final unit = "N.s/m");
    type RotationalDampingConstant = Real(final quantity = "RotationalDampingConstant", final unit = "N.m.s/rad");
  end SI;

  package Interfaces "Signal connectors"
    extends BevelRotor.Icons.Package;
    connector RealInput = input Real "Real input signal";
    connector RealOutput = output Real "Real output signal";
  end Interfaces;

  package Blocks "Generic input/output blocks"
    extends BevelRotor.Icons.Package;

    block StateSpace "Continuous linear time-invariant state-space system"
      parameter Integer nx(min = 0) = 0 "Number of states";
      parameter Integer nu(min = 0) = 0 "Number of inputs";
      parameter Integer ny(min = 0) = 0 "Number of outputs";
      parameter Real A[nx, nx] = zeros(nx, nx) "State matrix";
      parameter Real B[nx, nu] = zeros(nx, nu) "Input matrix";
      parameter Real C[ny, nx] = zeros(ny, nx) "Output matrix";
      parameter Real D[ny, nu] = zeros(ny, nu) "Feedthrough matrix";
      parameter Real x0[nx] = zeros(nx) "Initial state";
      BevelRotor.Interfaces.RealInput u[nu] "Inputs";
      BevelRotor.Interfaces.RealOutput y[ny] "Outputs";
      Real x[nx](start = x0, each fixed = true) "States";
    equation
      der(x) = A * x + B * u;
      y = C * x + D * u;
      annotation (Documentation(info = "<html>
<p>Continuous LTI system with fixed initial state <code>x(0) = x0</code>:</p>
<pre>
  der(x) = A*x + B*u
       y = C*x + D*u
</pre>
<p>The dimensions <code>nx</code>, <code>nu</code>, <code>ny</code> are given explicitly so that
the block works in tools that do not infer array sizes from modifiers.</p>
</html>"));
    end StateSpace;

    block Sine "Harmonic signal y = amplitude*sin(w*time + phase) + offset"
      parameter Real amplitude = 1 "Amplitude";
      parameter BevelRotor.SI.AngularFrequency w = 1 "Angular frequency";
      parameter BevelRotor.SI.Angle phase = 0 "Phase at time = 0";
      parameter Real offset = 0 "Offset";
      BevelRotor.Interfaces.RealOutput y "Signal";
    equation
      y = amplitude * sin(w * time + phase) + offset;
    end Sine;
  end Blocks;

  package Examples "Small self-contained examples"
    extends BevelRotor.Icons.Package;

    model TorsionalOscillator "One lightly damped torsional mode driven by M = M0*sin(w*time)"
      parameter BevelRotor.SI.MomentOfInertia J = 0.01 "Inertia";
      parameter BevelRotor.SI.RotationalSpringConstant k = 400 "Stiffness";
      parameter BevelRotor.SI.RotationalDampingConstant d = 0.02 "Damping";
      parameter BevelRotor.SI.Torque M0 = 1 "Excitation amplitude";
      parameter BevelRotor.SI.AngularFrequency w = 12 "Excitation angular frequency";
      BevelRotor.Blocks.Sine excitation(amplitude = M0, w = w) "Torsional excitation";
      BevelRotor.Blocks.StateSpace plant(nx = 2, nu = 1, ny = 1,
        A = [0, 1; -k / J, -d / J], B = [0; 1 / J], C = [1, 0], D = [0]) "Torsional mode";
      output BevelRotor.SI.Angle phi "Twist angle";
    equation
      connect(excitation.y, plant.u[1]);
      phi = plant.y[1];
      annotation (experiment(StartTime = 0, StopTime = 2, Tolerance = 1e-08, Interval = 0.001));
    end TorsionalOscillator;
  end Examples;

  package Icons "Icon classes"
    partial package Package "Icon for packages"
    end Package;
  end Icons;

  annotation (version = "0.1.0", Documentation(info = "<html>
<p>Hand-written support library for models exported by the Python package
<code>bevelrotor</code> (<code>bevelrotor.export.modelica</code>). It does not use the Modelica
Standard Library, so it can be checked with compilers that ship without it (e.g. rumoca).</p>
</html>"));
end BevelRotor;
