<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mgfmu plant: droop-controlled islanded microgrid `reference`" guid="{39d5c5fb-b43f-90c9-5cdf-71faabab0b7a}" description="Islanded AC microgrid of 4 droop-controlled inverter DGs, 5 buses, 4 lines and 5 constant-impedance loads; fidelity 1 = phasor (quasi-static network), 2 = averaged dq (Pogaku et al. 2007). Starts at the droop steady state of its inputs." version="0.1.0" generationTool="mgfmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="mgfmu_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V/var">
      <BaseUnit A="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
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
    <ScalarVariable name="solver.h_max_phasor" valueReference="2" description="largest internal RK4 substep of the phasor fidelity (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.h_max_dq" valueReference="3" description="largest internal RK4 substep of the averaged dq fidelity (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="5e-5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].m_P" valueReference="4" description="P-f droop coefficient of DG1 (DG1): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.002" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].n_Q" valueReference="5" description="Q-V droop coefficient of DG1 (DG1): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].m_P" valueReference="6" description="P-f droop coefficient of DG2 (DG2): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.002" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].n_Q" valueReference="7" description="Q-V droop coefficient of DG2 (DG2): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.001" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].m_P" valueReference="8" description="P-f droop coefficient of DG3 (DG3): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.003" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].n_Q" valueReference="9" description="Q-V droop coefficient of DG3 (DG3): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.0015" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].m_P" valueReference="10" description="P-f droop coefficient of DG4 (DG4): rad/s per W of peak-dq active power" causality="parameter" variability="fixed">
      <Real unit="rad/s/W" start="0.003" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].n_Q" valueReference="11" description="Q-V droop coefficient of DG4 (DG4): V (peak phase) per var of peak-dq reactive power" causality="parameter" variability="fixed">
      <Real unit="V/var" start="0.0015" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega_n" valueReference="12" description="secondary set-point of DG1's P-f droop, omega_1 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].v_n" valueReference="13" description="voltage set-point of DG1's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega_n" valueReference="14" description="secondary set-point of DG2's P-f droop, omega_2 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].v_n" valueReference="15" description="voltage set-point of DG2's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega_n" valueReference="16" description="secondary set-point of DG3's P-f droop, omega_3 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].v_n" valueReference="17" description="voltage set-point of DG3's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega_n" valueReference="18" description="secondary set-point of DG4's P-f droop, omega_4 = omega_n - m_P*P (rad/s); the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)" causality="input" variability="continuous">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].v_n" valueReference="19" description="voltage set-point of DG4's Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); must be &gt; 0, so min is the smallest positive double" causality="input" variability="continuous">
      <Real unit="V" start="338.8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="load[1].scale" valueReference="20" description="multiplier of load L1 (L1): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[2].scale" valueReference="21" description="multiplier of load L2 (L2): its admittance is scale times the rated one (P = 10000 W, Q = 5000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[3].scale" valueReference="22" description="multiplier of load L3 (L3): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[4].scale" valueReference="23" description="multiplier of load L4 (L4): its admittance is scale times the rated one (P = 10000 W, Q = 5000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="load[5].scale" valueReference="24" description="multiplier of load L5 (L5): its admittance is scale times the rated one (P = 7000 W, Q = 4000 var three-phase at 415 V line-to-line); 1 = rated, &gt;= 0" causality="input" variability="continuous">
      <Real start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega" valueReference="25" description="angular frequency of DG1 (DG1) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].P" valueReference="26" description="measured (low-pass filtered) active power of DG1 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].Q" valueReference="27" description="measured (low-pass filtered) reactive power of DG1, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].mP_P" valueReference="28" description="droop term m_P*P of DG1 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].v" valueReference="29" description="output (filter capacitor) voltage magnitude of DG1 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].delta" valueReference="30" description="angle of DG1's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega" valueReference="31" description="angular frequency of DG2 (DG2) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].P" valueReference="32" description="measured (low-pass filtered) active power of DG2 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].Q" valueReference="33" description="measured (low-pass filtered) reactive power of DG2, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].mP_P" valueReference="34" description="droop term m_P*P of DG2 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].v" valueReference="35" description="output (filter capacitor) voltage magnitude of DG2 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].delta" valueReference="36" description="angle of DG2's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega" valueReference="37" description="angular frequency of DG3 (DG3) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].P" valueReference="38" description="measured (low-pass filtered) active power of DG3 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].Q" valueReference="39" description="measured (low-pass filtered) reactive power of DG3, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].mP_P" valueReference="40" description="droop term m_P*P of DG3 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].v" valueReference="41" description="output (filter capacitor) voltage magnitude of DG3 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].delta" valueReference="42" description="angle of DG3's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega" valueReference="43" description="angular frequency of DG4 (DG4) (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].P" valueReference="44" description="measured (low-pass filtered) active power of DG4 at its filter capacitor (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].Q" valueReference="45" description="measured (low-pass filtered) reactive power of DG4, positive when supplying lagging loads (var), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="var"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].mP_P" valueReference="46" description="droop term m_P*P of DG4 (rad/s), P in the peak-dq convention whatever power_convention says" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].v" valueReference="47" description="output (filter capacitor) voltage magnitude of DG4 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].delta" valueReference="48" description="angle of DG4's reference frame against DG1's (rad), diagnostic" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="bus[1].v" valueReference="49" description="voltage magnitude of bus B1 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[2].v" valueReference="50" description="voltage magnitude of bus B2 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[3].v" valueReference="51" description="voltage magnitude of bus B3 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[4].v" valueReference="52" description="voltage magnitude of bus B4 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="bus[5].v" valueReference="53" description="voltage magnitude of bus B5 (V, peak phase)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="load[1].P" valueReference="54" description="active power drawn by load L1 (L1) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[2].P" valueReference="55" description="active power drawn by load L2 (L2) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[3].P" valueReference="56" description="active power drawn by load L3 (L3) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[4].P" valueReference="57" description="active power drawn by load L4 (L4) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="load[5].P" valueReference="58" description="active power drawn by load L5 (L5) (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="network.P_loss" valueReference="59" description="resistive losses of all coupling inductors, feeders and lines (W), peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power) when power_convention has its start value; see power_convention" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="26"/>
      <Unknown index="27"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="26"/>
      <Unknown index="27"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
