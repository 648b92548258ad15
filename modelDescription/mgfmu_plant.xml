<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mgfmu plant: droop-controlled islanded microgrid `reference`" guid="{d714c218-e53f-f45f-264d-64a72509dad2}" description="Islanded AC microgrid of 4 droop-controlled inverter DGs, 5 buses, 4 lines and 5 constant-impedance loads; fidelity 1 = phasor (quasi-static network), 2 = averaged dq (Pogaku et al. 2007). Starts at the droop steady state of its inputs." version="0.1.0" generationTool="mgfmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="mgfmu_plant" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="mgfmu_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A.s">
      <BaseUnit s="1" A="1"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit s="-1" A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="V/s">
      <BaseUnit kg="1" m="2" s="-4" A="-1"/>
    </Unit>
    <Unit name="V/var">
      <BaseUnit A="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="W/s">
      <BaseUnit kg="1" m="2" s="-4"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s/W">
      <BaseUnit kg="-1" m="-2" s="2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="var">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="var/s">
      <BaseUnit kg="1" m="2" s="-4"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings from the model (fmi2Warning)"/>
    <Category name="logStatusError" description="Errors: rejected calls and failed steps (fmi2Error)"/>
    <Category name="logStatusFatal" description="Fatal errors (fmi2Fatal)"/>
    <Category name="logEvents" description="Model events: attack onsets, alarms, link isolation"/>
    <Category name="logCalls" description="Every fmi2 function call with its arguments"/>
    <Category name="logAll" description="Everything above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="fidelity" valueReference="0" description="model fidelity: 1 = phasor (quasi-static network, droop and power-filter dynamics), 2 = averaged dq (Pogaku et al. 2007: power, voltage and current loops, LC filter, R-L network)" causality="parameter" variability="fixed">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="power_convention" valueReference="1" description="convention of the power outputs: 1 = peak-dq v_d*i_d+v_q*i_q with peak-phase dq values (2/3 of three-phase power, the paper's), 2 = true three-phase power; does not change the dynamics" causality="parameter" variability="fixed">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="solver.h_max_phasor" valueReference="2" description="largest internal RK4 substep of the phasor fidelity in co-simulation (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.h_max_dq" valueReference="3" description="largest internal RK4 substep of the averaged dq fidelity in co-simulation, when solver.method_dq = 1 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="5e-5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.method_dq" valueReference="4" description="integrator of the averaged dq fidelity in co-simulation: 1 = classical RK4 in equal substeps of solver.h_max_dq (the accuracy reference), 2 = Rosenbrock-W ROS34PW2 (L-stable, third order, dense Jacobian) with error control at solver.rtol_dq, large steps where the fast loops are at rest; 0 = 2 for systems of up to 900 dq states (11 per DG and 2 per branch), 1 above" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rtol_dq" valueReference="5" description="relative tolerance of solver.method_dq = 2: each step's error estimate stays below rtol_dq times the larger of the state's magnitude and the largest start value of its kind (1)" causality="parameter" variability="fixed">
      <Real unit="1" start="1e-6" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].m_P" valueReference="6" description="P-f droop coefficient of DG1 (DG1): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.002" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].n_Q" valueReference="7" description="Q-V droop coefficient of DG1 (DG1): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].m_P" valueReference="8" description="P-f droop coefficient of DG2 (DG2): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.002" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].n_Q" valueReference="9" description="Q-V droop coefficient of DG2 (DG2): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].m_P" valueReference="10" description="P-f droop coefficient of DG3 (DG3): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.003" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].n_Q" valueReference="11" description="Q-V droop coefficient of DG3 (DG3): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.0015" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].m_P" valueReference="12" description="P-f droop coefficient of DG4 (DG4): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.003" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].n_Q" valueReference="13" description="Q-V droop coefficient of DG4 (DG4): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.0015" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega_n" valueReference="14" description="secondary set-point of DG1's P-f droop, omega_1 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].v_n" valueReference="15" description="voltage set-point of DG1's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega_n" valueReference="16" description="secondary set-point of DG2's P-f droop, omega_2 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].v_n" valueReference="17" description="voltage set-point of DG2's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega_n" valueReference="18" description="secondary set-point of DG3's P-f droop, omega_3 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].v_n" valueReference="19" description="voltage set-point of DG3's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega_n" valueReference="20" description="secondary set-point of DG4's P-f droop, omega_4 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].v_n" valueReference="21" description="voltage set-point of DG4's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="load[1].scale" valueReference="22" description="multiplier of load L1 (L1): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[2].scale" valueReference="23" description="multiplier of load L2 (L2): its admittance is scale times the rated one (P = 10000 W, Q = 5000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[3].scale" valueReference="24" description="multiplier of load L3 (L3): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[4].scale" valueReference="25" description="multiplier of load L4 (L4): its admittance is scale times the rated one (P = 10000 W, Q = 5000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[5].scale" valueReference="26" description="multiplier of load L5 (L5): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega" valueReference="27" description="angular frequency of DG1 (DG1) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].P" valueReference="28" description="measured (low-pass filtered) active power of DG1 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].Q" valueReference="29" description="measured (low-pass filtered) reactive power of DG1, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].mP_P" valueReference="30" description="droop term m_P*P of DG1 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].v" valueReference="31" description="output (filter capacitor) voltage magnitude of DG1 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].delta" valueReference="32" description="angle of DG1's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega" valueReference="33" description="angular frequency of DG2 (DG2) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].P" valueReference="34" description="measured (low-pass filtered) active power of DG2 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].Q" valueReference="35" description="measured (low-pass filtered) reactive power of DG2, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].mP_P" valueReference="36" description="droop term m_P*P of DG2 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].v" valueReference="37" description="output (filter capacitor) voltage magnitude of DG2 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].delta" valueReference="38" description="angle of DG2's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega" valueReference="39" description="angular frequency of DG3 (DG3) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].P" valueReference="40" description="measured (low-pass filtered) active power of DG3 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].Q" valueReference="41" description="measured (low-pass filtered) reactive power of DG3, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].mP_P" valueReference="42" description="droop term m_P*P of DG3 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].v" valueReference="43" description="output (filter capacitor) voltage magnitude of DG3 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].delta" valueReference="44" description="angle of DG3's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega" valueReference="45" description="angular frequency of DG4 (DG4) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].P" valueReference="46" description="measured (low-pass filtered) active power of DG4 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].Q" valueReference="47" description="measured (low-pass filtered) reactive power of DG4, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].mP_P" valueReference="48" description="droop term m_P*P of DG4 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].v" valueReference="49" description="output (filter capacitor) voltage magnitude of DG4 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].delta" valueReference="50" description="angle of DG4's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="bus[1].v" valueReference="51" description="voltage magnitude of bus B1 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[2].v" valueReference="52" description="voltage magnitude of bus B2 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[3].v" valueReference="53" description="voltage magnitude of bus B3 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[4].v" valueReference="54" description="voltage magnitude of bus B4 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[5].v" valueReference="55" description="voltage magnitude of bus B5 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="load[1].P" valueReference="56" description="active power drawn by load L1 (L1) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[2].P" valueReference="57" description="active power drawn by load L2 (L2) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[3].P" valueReference="58" description="active power drawn by load L3 (L3) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[4].P" valueReference="59" description="active power drawn by load L4 (L4) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[5].P" valueReference="60" description="active power drawn by load L5 (L5) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="network.P_loss" valueReference="61" description="resistive losses of all coupling inductors, feeders and lines (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[1].delta" valueReference="62" description="phasor fidelity continuous state (Model Exchange): angle of DG1's voltage against DG1's (rad); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[2].delta" valueReference="63" description="phasor fidelity continuous state (Model Exchange): angle of DG2's voltage against DG1's (rad); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[3].delta" valueReference="64" description="phasor fidelity continuous state (Model Exchange): angle of DG3's voltage against DG1's (rad); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[4].delta" valueReference="65" description="phasor fidelity continuous state (Model Exchange): angle of DG4's voltage against DG1's (rad); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[1].P_f" valueReference="66" description="phasor fidelity continuous state (Model Exchange): filtered active power of DG1 (peak-dq W, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="6720.909531563408"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[2].P_f" valueReference="67" description="phasor fidelity continuous state (Model Exchange): filtered active power of DG2 (peak-dq W, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="6720.909531563416"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[3].P_f" valueReference="68" description="phasor fidelity continuous state (Model Exchange): filtered active power of DG3 (peak-dq W, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="4480.606354148258"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[4].P_f" valueReference="69" description="phasor fidelity continuous state (Model Exchange): filtered active power of DG4 (peak-dq W, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="4480.606354148263"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[1].Q_f" valueReference="70" description="phasor fidelity continuous state (Model Exchange): filtered reactive power of DG1 (peak-dq var, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="4726.391178669844"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[2].Q_f" valueReference="71" description="phasor fidelity continuous state (Model Exchange): filtered reactive power of DG2 (peak-dq var, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="4726.391178669856"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[3].Q_f" valueReference="72" description="phasor fidelity continuous state (Model Exchange): filtered reactive power of DG3 (peak-dq var, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="2790.251654452889"/>
    </ScalarVariable>
    <ScalarVariable name="phasor.dg[4].Q_f" valueReference="73" description="phasor fidelity continuous state (Model Exchange): filtered reactive power of DG4 (peak-dq var, whatever power_convention says); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="2790.251654452896"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].delta" valueReference="74" description="averaged-dq fidelity continuous state (Model Exchange): angle of the DG frame against DG1's of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].P_f" valueReference="75" description="averaged-dq fidelity continuous state (Model Exchange): filtered active power (peak-dq, whatever power_convention says) of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="6720.909531563408"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].Q_f" valueReference="76" description="averaged-dq fidelity continuous state (Model Exchange): filtered reactive power (peak-dq) of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="4726.391178669844"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].phi_d" valueReference="77" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, d axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].phi_q" valueReference="78" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, q axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].gamma_d" valueReference="79" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, d axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].gamma_q" valueReference="80" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, q axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].i_ld" valueReference="81" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, d axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="20.118049897068286"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].i_lq" valueReference="82" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, q axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="8.902798171396793"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].v_od" valueReference="83" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, d axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="334.0736088214403"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[1].v_oq" valueReference="84" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, q axis of DG1; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].delta" valueReference="85" description="averaged-dq fidelity continuous state (Model Exchange): angle of the DG frame against DG1's of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].P_f" valueReference="86" description="averaged-dq fidelity continuous state (Model Exchange): filtered active power (peak-dq, whatever power_convention says) of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="6720.909531563416"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].Q_f" valueReference="87" description="averaged-dq fidelity continuous state (Model Exchange): filtered reactive power (peak-dq) of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="4726.391178669856"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].phi_d" valueReference="88" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, d axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].phi_q" valueReference="89" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, q axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].gamma_d" valueReference="90" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, d axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].gamma_q" valueReference="91" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, q axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].i_ld" valueReference="92" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, d axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="20.118049897068307"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].i_lq" valueReference="93" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, q axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="8.902798171396828"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].v_od" valueReference="94" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, d axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="334.0736088214403"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[2].v_oq" valueReference="95" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, q axis of DG2; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].delta" valueReference="96" description="averaged-dq fidelity continuous state (Model Exchange): angle of the DG frame against DG1's of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].P_f" valueReference="97" description="averaged-dq fidelity continuous state (Model Exchange): filtered active power (peak-dq, whatever power_convention says) of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="4480.606354148258"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].Q_f" valueReference="98" description="averaged-dq fidelity continuous state (Model Exchange): filtered reactive power (peak-dq) of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="2790.251654452889"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].phi_d" valueReference="99" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, d axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].phi_q" valueReference="100" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, q axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].gamma_d" valueReference="101" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, d axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].gamma_q" valueReference="102" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, q axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].i_ld" valueReference="103" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, d axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="13.390348336913164"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].i_lq" valueReference="104" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, q axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="3.0852525233703734"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].v_od" valueReference="105" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, d axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="334.61462251856244"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[3].v_oq" valueReference="106" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, q axis of DG3; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].delta" valueReference="107" description="averaged-dq fidelity continuous state (Model Exchange): angle of the DG frame against DG1's of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].P_f" valueReference="108" description="averaged-dq fidelity continuous state (Model Exchange): filtered active power (peak-dq, whatever power_convention says) of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="W" nominal="4480.606354148263"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].Q_f" valueReference="109" description="averaged-dq fidelity continuous state (Model Exchange): filtered reactive power (peak-dq) of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="var" nominal="2790.251654452896"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].phi_d" valueReference="110" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, d axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].phi_q" valueReference="111" description="averaged-dq fidelity continuous state (Model Exchange): voltage PI integrator, q axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].gamma_d" valueReference="112" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, d axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].gamma_q" valueReference="113" description="averaged-dq fidelity continuous state (Model Exchange): current PI integrator, q axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A.s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].i_ld" valueReference="114" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, d axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="13.390348336913176"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].i_lq" valueReference="115" description="averaged-dq fidelity continuous state (Model Exchange): filter inductor current, q axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="3.0852525233703965"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].v_od" valueReference="116" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, d axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="334.61462251856244"/>
    </ScalarVariable>
    <ScalarVariable name="dq.dg[4].v_oq" valueReference="117" description="averaged-dq fidelity continuous state (Model Exchange): filter capacitor voltage, q axis of DG4; constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="V" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[1].i_re" valueReference="118" description="averaged-dq fidelity continuous state (Model Exchange): current from DG1 through its coupling inductor and feeder, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="20.118049897068286"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[1].i_im" valueReference="119" description="averaged-dq fidelity continuous state (Model Exchange): current from DG1 through its coupling inductor and feeder, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="14.147753829893407"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[2].i_re" valueReference="120" description="averaged-dq fidelity continuous state (Model Exchange): current from DG2 through its coupling inductor and feeder, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="20.118049897068314"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[2].i_im" valueReference="121" description="averaged-dq fidelity continuous state (Model Exchange): current from DG2 through its coupling inductor and feeder, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="14.147753829893436"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[3].i_re" valueReference="122" description="averaged-dq fidelity continuous state (Model Exchange): current from DG3 through its coupling inductor and feeder, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="13.618866749018725"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[3].i_im" valueReference="123" description="averaged-dq fidelity continuous state (Model Exchange): current from DG3 through its coupling inductor and feeder, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="7.960015685750031"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[4].i_re" valueReference="124" description="averaged-dq fidelity continuous state (Model Exchange): current from DG4 through its coupling inductor and feeder, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="13.618866749018743"/>
    </ScalarVariable>
    <ScalarVariable name="dq.feeder[4].i_im" valueReference="125" description="averaged-dq fidelity continuous state (Model Exchange): current from DG4 through its coupling inductor and feeder, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="7.960015685750048"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[1].i_re" valueReference="126" description="averaged-dq fidelity continuous state (Model Exchange): current of line 1, from -&gt; to, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="1.7896537638872836"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[1].i_im" valueReference="127" description="averaged-dq fidelity continuous state (Model Exchange): current of line 1, from -&gt; to, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[2].i_re" valueReference="128" description="averaged-dq fidelity continuous state (Model Exchange): current of line 2, from -&gt; to, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="5.272765093904613"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[2].i_im" valueReference="129" description="averaged-dq fidelity continuous state (Model Exchange): current of line 2, from -&gt; to, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="4.0588644726868335"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[3].i_re" valueReference="130" description="averaged-dq fidelity continuous state (Model Exchange): current of line 3, from -&gt; to, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="5.272765093904636"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[3].i_im" valueReference="131" description="averaged-dq fidelity continuous state (Model Exchange): current of line 3, from -&gt; to, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="4.058864472686807"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[4].i_re" valueReference="132" description="averaged-dq fidelity continuous state (Model Exchange): current of line 4, from -&gt; to, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="1.7896537638872818"/>
    </ScalarVariable>
    <ScalarVariable name="dq.line[4].i_im" valueReference="133" description="averaged-dq fidelity continuous state (Model Exchange): current of line 4, from -&gt; to, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[1].i_re" valueReference="134" description="averaged-dq fidelity continuous state (Model Exchange): current into load L1, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="11.829212985131456"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[1].i_im" valueReference="135" description="averaged-dq fidelity continuous state (Model Exchange): current into load L1, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="7.822740557497605"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[2].i_re" valueReference="136" description="averaged-dq fidelity continuous state (Model Exchange): current into load L2, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="16.634938567050973"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[2].i_im" valueReference="137" description="averaged-dq fidelity continuous state (Model Exchange): current into load L2, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="10.226164485459112"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[3].i_re" valueReference="138" description="averaged-dq fidelity continuous state (Model Exchange): current into load L3, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="10.545530187809224"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[3].i_im" valueReference="139" description="averaged-dq fidelity continuous state (Model Exchange): current into load L3, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="8.117728945373583"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[4].i_re" valueReference="140" description="averaged-dq fidelity continuous state (Model Exchange): current into load L4, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="16.634938567050973"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[4].i_im" valueReference="141" description="averaged-dq fidelity continuous state (Model Exchange): current into load L4, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="10.226164485459105"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[5].i_re" valueReference="142" description="averaged-dq fidelity continuous state (Model Exchange): current into load L5, re part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="11.829212985131456"/>
    </ScalarVariable>
    <ScalarVariable name="dq.load[5].i_im" valueReference="143" description="averaged-dq fidelity continuous state (Model Exchange): current into load L5, im part in the common frame (DG1's) (A, peak phase); constant unless fidelity selects it" causality="local" variability="continuous">
      <Real unit="A" nominal="7.8227405574976"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[1].delta)" valueReference="144" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="63"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[2].delta)" valueReference="145" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="64"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[3].delta)" valueReference="146" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="65"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[4].delta)" valueReference="147" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="66"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[1].P_f)" valueReference="148" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="67"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[2].P_f)" valueReference="149" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="68"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[3].P_f)" valueReference="150" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="69"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[4].P_f)" valueReference="151" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="70"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[1].Q_f)" valueReference="152" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="71"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[2].Q_f)" valueReference="153" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="72"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[3].Q_f)" valueReference="154" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="73"/>
    </ScalarVariable>
    <ScalarVariable name="der(phasor.dg[4].Q_f)" valueReference="155" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="74"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].delta)" valueReference="156" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="75"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].P_f)" valueReference="157" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="76"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].Q_f)" valueReference="158" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="77"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].phi_d)" valueReference="159" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="78"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].phi_q)" valueReference="160" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="79"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].gamma_d)" valueReference="161" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="80"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].gamma_q)" valueReference="162" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="81"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].i_ld)" valueReference="163" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="82"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].i_lq)" valueReference="164" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="83"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].v_od)" valueReference="165" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="84"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[1].v_oq)" valueReference="166" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="85"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].delta)" valueReference="167" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="86"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].P_f)" valueReference="168" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="87"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].Q_f)" valueReference="169" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="88"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].phi_d)" valueReference="170" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="89"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].phi_q)" valueReference="171" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="90"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].gamma_d)" valueReference="172" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="91"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].gamma_q)" valueReference="173" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="92"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].i_ld)" valueReference="174" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="93"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].i_lq)" valueReference="175" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="94"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].v_od)" valueReference="176" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="95"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[2].v_oq)" valueReference="177" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="96"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].delta)" valueReference="178" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="97"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].P_f)" valueReference="179" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="98"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].Q_f)" valueReference="180" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="99"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].phi_d)" valueReference="181" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="100"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].phi_q)" valueReference="182" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="101"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].gamma_d)" valueReference="183" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="102"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].gamma_q)" valueReference="184" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="103"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].i_ld)" valueReference="185" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="104"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].i_lq)" valueReference="186" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="105"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].v_od)" valueReference="187" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="106"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[3].v_oq)" valueReference="188" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="107"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].delta)" valueReference="189" description="time derivative of the state (rad/s)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="108"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].P_f)" valueReference="190" description="time derivative of the state (W/s)" causality="local" variability="continuous">
      <Real unit="W/s" derivative="109"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].Q_f)" valueReference="191" description="time derivative of the state (var/s)" causality="local" variability="continuous">
      <Real unit="var/s" derivative="110"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].phi_d)" valueReference="192" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="111"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].phi_q)" valueReference="193" description="time derivative of the state (V)" causality="local" variability="continuous">
      <Real unit="V" derivative="112"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].gamma_d)" valueReference="194" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="113"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].gamma_q)" valueReference="195" description="time derivative of the state (A)" causality="local" variability="continuous">
      <Real unit="A" derivative="114"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].i_ld)" valueReference="196" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="115"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].i_lq)" valueReference="197" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="116"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].v_od)" valueReference="198" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="117"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.dg[4].v_oq)" valueReference="199" description="time derivative of the state (V/s)" causality="local" variability="continuous">
      <Real unit="V/s" derivative="118"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[1].i_re)" valueReference="200" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="119"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[1].i_im)" valueReference="201" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="120"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[2].i_re)" valueReference="202" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="121"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[2].i_im)" valueReference="203" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="122"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[3].i_re)" valueReference="204" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="123"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[3].i_im)" valueReference="205" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="124"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[4].i_re)" valueReference="206" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="125"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.feeder[4].i_im)" valueReference="207" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="126"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[1].i_re)" valueReference="208" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="127"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[1].i_im)" valueReference="209" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="128"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[2].i_re)" valueReference="210" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="129"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[2].i_im)" valueReference="211" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="130"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[3].i_re)" valueReference="212" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="131"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[3].i_im)" valueReference="213" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="132"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[4].i_re)" valueReference="214" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="133"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.line[4].i_im)" valueReference="215" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="134"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[1].i_re)" valueReference="216" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="135"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[1].i_im)" valueReference="217" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="136"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[2].i_re)" valueReference="218" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="137"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[2].i_im)" valueReference="219" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="138"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[3].i_re)" valueReference="220" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="139"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[3].i_im)" valueReference="221" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="140"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[4].i_re)" valueReference="222" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="141"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[4].i_im)" valueReference="223" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="142"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[5].i_re)" valueReference="224" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="143"/>
    </ScalarVariable>
    <ScalarVariable name="der(dq.load[5].i_im)" valueReference="225" description="time derivative of the state (A/s)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="144"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
    </Outputs>
    <Derivatives>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies="15 17 67 68"/>
      <Unknown index="147" dependencies="15 19 67 69"/>
      <Unknown index="148" dependencies="15 21 67 70"/>
      <Unknown index="149" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 71 72 73 74"/>
      <Unknown index="150" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 68 71 72 73 74"/>
      <Unknown index="151" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 69 71 72 73 74"/>
      <Unknown index="152" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 70 71 72 73 74"/>
      <Unknown index="153" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 71 72 73 74"/>
      <Unknown index="154" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 71 72 73 74"/>
      <Unknown index="155" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 71 72 73 74"/>
      <Unknown index="156" dependencies="15 16 18 20 22 23 24 25 26 27 63 64 65 66 67 71 72 73 74"/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="159" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="160" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="161" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="162" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="163" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="164" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="165" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="166" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="167" dependencies="15 16 75 76 77 78 79 80 81 82 83 84 85 119 120"/>
      <Unknown index="168" dependencies="15 17 76 87"/>
      <Unknown index="169" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="170" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="171" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="172" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="173" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="174" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="175" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="176" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="177" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="178" dependencies="17 18 86 87 88 89 90 91 92 93 94 95 96 121 122"/>
      <Unknown index="179" dependencies="15 19 76 98"/>
      <Unknown index="180" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="181" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="182" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="183" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="184" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="185" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="186" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="187" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="188" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="189" dependencies="19 20 97 98 99 100 101 102 103 104 105 106 107 123 124"/>
      <Unknown index="190" dependencies="15 21 76 109"/>
      <Unknown index="191" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="192" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="193" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="194" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="195" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="196" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="197" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="198" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="199" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="200" dependencies="21 22 108 109 110 111 112 113 114 115 116 117 118 125 126"/>
      <Unknown index="201" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="202" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="203" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="204" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="205" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="206" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="207" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="208" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="209" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="210" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="211" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="212" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="213" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="214" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="215" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="216" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="217" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="218" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="219" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="220" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="221" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="222" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="223" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="224" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="225" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
      <Unknown index="226" dependencies="15 23 24 25 26 27 75 76 84 85 86 95 96 97 106 107 108 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="196"/>
      <Unknown index="197"/>
      <Unknown index="198"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="204"/>
      <Unknown index="205"/>
      <Unknown index="206"/>
      <Unknown index="207"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
      <Unknown index="210"/>
      <Unknown index="211"/>
      <Unknown index="212"/>
      <Unknown index="213"/>
      <Unknown index="214"/>
      <Unknown index="215"/>
      <Unknown index="216"/>
      <Unknown index="217"/>
      <Unknown index="218"/>
      <Unknown index="219"/>
      <Unknown index="220"/>
      <Unknown index="221"/>
      <Unknown index="222"/>
      <Unknown index="223"/>
      <Unknown index="224"/>
      <Unknown index="225"/>
      <Unknown index="226"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
