<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mgfmu controller (reference)" guid="{09f8a077-cc4b-8a80-4f6c-ac83faf78642}" description="Cyber-resilient distributed secondary control of 4 DGs: leader-follower frequency control and leaderless power sharing over the control layer Sigma with the hidden auxiliary layer Pi, per-link attack detection and optional link isolation" version="0.1.0" generationTool="mgfmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="8">
  <ModelExchange modelIdentifier="mgfmu_controller" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="mgfmu_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="beta" valueReference="0" description="gain beta &gt; 0 of the coupling between Sigma and the auxiliary layer Pi (paper eqs. (u_w), (u_P)); also divides in the Pi estimates (1); min is the smallest positive double" causality="parameter" variability="fixed">
      <Real unit="1" start="2.0" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="omega_star" valueReference="1" description="frequency reference omega* &gt; 0 fed to the leaders (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="314.0" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="c_omega" valueReference="2" description="rate gain of the frequency controller u_omega, 1 reproduces the paper; 0 switches frequency control off (1/s)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_P" valueReference="3" description="rate gain of the power-sharing controller u_P, 1 reproduces the paper; 0 switches power sharing off (1/s)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="aux_layer" valueReference="4" description="auxiliary layer Pi present: true uses every beta term and runs detection; false is the paper's case 1 (no Pi: beta terms dropped, z and zeta held, detection off). Tunable" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="isolate" valueReference="5" description="isolate alarmed links: the edge leaves Sigma and Pi (both directions) if the rest stays connected with a path to a leader; latched while true, false restores every edge. Tunable" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="6" description="seed of the splitmix64 draw of dg[i].z0, dg[i].zeta0 (uniform in [-1,1) rad/s); a changed seed redraws those still at their start values" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="detection.threshold_omega" valueReference="7" description="alarm threshold on the frequency residual statistic min over m &lt;= lag_steps of |rx[i,j].omega(t) - omega_hat(t - m h)| (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="detection.threshold_mP_P" valueReference="8" description="alarm threshold on the same statistic for m_P*P (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="detection.dwell" valueReference="9" description="time a statistic must stay above its threshold before the alarm rises, and below before it falls (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.005" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="detection.lag_steps" valueReference="10" description="communication points of lag tolerated between what Sigma delivers and the Pi values (1: Jacobi master, 0: exact coupling)" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="64"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].g" valueReference="11" description="pinning gain g_1 of DG1; &gt; 0 makes DG1 a leader that receives omega_star (1)" causality="parameter" variability="fixed">
      <Real unit="1" start="1.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].z0" valueReference="12" description="initial frequency auxiliary state z_1(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.1331231503445618"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].zeta0" valueReference="13" description="initial power auxiliary state zeta_1(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="-0.1114705983472839"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega_n0" valueReference="14" description="initial droop set-point omega_n_1(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].g" valueReference="15" description="pinning gain g_2 of DG2; &gt; 0 makes DG2 a leader that receives omega_star (1)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].z0" valueReference="16" description="initial frequency auxiliary state z_2(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.49156351452540226"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].zeta0" valueReference="17" description="initial power auxiliary state zeta_2(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.525788783823522"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega_n0" valueReference="18" description="initial droop set-point omega_n_2(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="327.44181906312684"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].g" valueReference="19" description="pinning gain g_3 of DG3; &gt; 0 makes DG3 a leader that receives omega_star (1)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].z0" valueReference="20" description="initial frequency auxiliary state z_3(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.9420055071735924"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].zeta0" valueReference="21" description="initial power auxiliary state zeta_3(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.754697373528346"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega_n0" valueReference="22" description="initial droop set-point omega_n_3(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].g" valueReference="23" description="pinning gain g_4 of DG4; &gt; 0 makes DG4 a leader that receives omega_star (1)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].z0" valueReference="24" description="initial frequency auxiliary state z_4(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="-0.11128156588845584"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].zeta0" valueReference="25" description="initial power auxiliary state zeta_4(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.04613435970196278"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega_n0" valueReference="26" description="initial droop set-point omega_n_4(0) (rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="327.4418190624448"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega" valueReference="27" description="measured frequency omega_1 of DG1, the true local value; also what Pi carries to the neighbours (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].mP_P" valueReference="28" description="m_P,1*P_1 of DG1 from its measured active power, the true local value; also what Pi carries (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega" valueReference="29" description="measured frequency omega_2 of DG2, the true local value; also what Pi carries to the neighbours (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].mP_P" valueReference="30" description="m_P,2*P_2 of DG2 from its measured active power, the true local value; also what Pi carries (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega" valueReference="31" description="measured frequency omega_3 of DG3, the true local value; also what Pi carries to the neighbours (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].mP_P" valueReference="32" description="m_P,3*P_3 of DG3 from its measured active power, the true local value; also what Pi carries (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega" valueReference="33" description="measured frequency omega_4 of DG4, the true local value; also what Pi carries to the neighbours (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].mP_P" valueReference="34" description="m_P,4*P_4 of DG4 from its measured active power, the true local value; also what Pi carries (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].omega_n" valueReference="35" description="nominal-frequency set-point omega_n_1 = omega_n_1(0) + integral(u_omega_1 + u_P_1) to the primary droop omega = omega_n - m_P P (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].u_omega" valueReference="36" description="frequency control u_omega_1 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].u_P" valueReference="37" description="power-sharing control u_P_1 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].z" valueReference="38" description="frequency auxiliary state z_1 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[1].zeta" valueReference="39" description="power auxiliary state zeta_1 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].omega_n" valueReference="40" description="nominal-frequency set-point omega_n_2 = omega_n_2(0) + integral(u_omega_2 + u_P_2) to the primary droop omega = omega_n - m_P P (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].u_omega" valueReference="41" description="frequency control u_omega_2 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].u_P" valueReference="42" description="power-sharing control u_P_2 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].z" valueReference="43" description="frequency auxiliary state z_2 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[2].zeta" valueReference="44" description="power auxiliary state zeta_2 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].omega_n" valueReference="45" description="nominal-frequency set-point omega_n_3 = omega_n_3(0) + integral(u_omega_3 + u_P_3) to the primary droop omega = omega_n - m_P P (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].u_omega" valueReference="46" description="frequency control u_omega_3 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].u_P" valueReference="47" description="power-sharing control u_P_3 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].z" valueReference="48" description="frequency auxiliary state z_3 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[3].zeta" valueReference="49" description="power auxiliary state zeta_3 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].omega_n" valueReference="50" description="nominal-frequency set-point omega_n_4 = omega_n_4(0) + integral(u_omega_4 + u_P_4) to the primary droop omega = omega_n - m_P P (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].u_omega" valueReference="51" description="frequency control u_omega_4 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].u_P" valueReference="52" description="power-sharing control u_P_4 (rad/s2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].z" valueReference="53" description="frequency auxiliary state z_4 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dg[4].zeta" valueReference="54" description="power auxiliary state zeta_4 of Pi (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].omega" valueReference="55" description="frequency of DG2 as DG1 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].mP_P" valueReference="56" description="m_P*P of DG2 as DG1 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].omega_hat" valueReference="57" description="DG1's Pi estimate of omega_2, (1/beta)(zbar/beta - wbar) with zbar = beta z_2, wbar = z_2 - beta omega_2; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].r_omega" valueReference="58" description="frequency residual rx[1,2].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].mP_P_hat" valueReference="59" description="DG1's Pi estimate of m_P,2 P_2, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_2, xbar = zeta_2 + beta m_P,2 P_2; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].r_mP_P" valueReference="60" description="power residual rx[1,2].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].alarm" valueReference="61" description="attack alarm on link 2-&gt;1: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].t_alarm" valueReference="62" description="time the alarm of link 2-&gt;1 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].isolated" valueReference="63" description="edge {1,2} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].omega" valueReference="64" description="frequency of DG4 as DG1 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].mP_P" valueReference="65" description="m_P*P of DG4 as DG1 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].omega_hat" valueReference="66" description="DG1's Pi estimate of omega_4, (1/beta)(zbar/beta - wbar) with zbar = beta z_4, wbar = z_4 - beta omega_4; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].r_omega" valueReference="67" description="frequency residual rx[1,4].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].mP_P_hat" valueReference="68" description="DG1's Pi estimate of m_P,4 P_4, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_4, xbar = zeta_4 + beta m_P,4 P_4; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].r_mP_P" valueReference="69" description="power residual rx[1,4].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].alarm" valueReference="70" description="attack alarm on link 4-&gt;1: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].t_alarm" valueReference="71" description="time the alarm of link 4-&gt;1 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].isolated" valueReference="72" description="edge {1,4} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].omega" valueReference="73" description="frequency of DG1 as DG2 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].mP_P" valueReference="74" description="m_P*P of DG1 as DG2 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].omega_hat" valueReference="75" description="DG2's Pi estimate of omega_1, (1/beta)(zbar/beta - wbar) with zbar = beta z_1, wbar = z_1 - beta omega_1; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].r_omega" valueReference="76" description="frequency residual rx[2,1].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].mP_P_hat" valueReference="77" description="DG2's Pi estimate of m_P,1 P_1, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_1, xbar = zeta_1 + beta m_P,1 P_1; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].r_mP_P" valueReference="78" description="power residual rx[2,1].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].alarm" valueReference="79" description="attack alarm on link 1-&gt;2: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].t_alarm" valueReference="80" description="time the alarm of link 1-&gt;2 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].isolated" valueReference="81" description="edge {2,1} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].omega" valueReference="82" description="frequency of DG3 as DG2 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].mP_P" valueReference="83" description="m_P*P of DG3 as DG2 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].omega_hat" valueReference="84" description="DG2's Pi estimate of omega_3, (1/beta)(zbar/beta - wbar) with zbar = beta z_3, wbar = z_3 - beta omega_3; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].r_omega" valueReference="85" description="frequency residual rx[2,3].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].mP_P_hat" valueReference="86" description="DG2's Pi estimate of m_P,3 P_3, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_3, xbar = zeta_3 + beta m_P,3 P_3; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].r_mP_P" valueReference="87" description="power residual rx[2,3].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].alarm" valueReference="88" description="attack alarm on link 3-&gt;2: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].t_alarm" valueReference="89" description="time the alarm of link 3-&gt;2 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].isolated" valueReference="90" description="edge {2,3} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].omega" valueReference="91" description="frequency of DG2 as DG3 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].mP_P" valueReference="92" description="m_P*P of DG2 as DG3 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].omega_hat" valueReference="93" description="DG3's Pi estimate of omega_2, (1/beta)(zbar/beta - wbar) with zbar = beta z_2, wbar = z_2 - beta omega_2; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].r_omega" valueReference="94" description="frequency residual rx[3,2].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].mP_P_hat" valueReference="95" description="DG3's Pi estimate of m_P,2 P_2, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_2, xbar = zeta_2 + beta m_P,2 P_2; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].r_mP_P" valueReference="96" description="power residual rx[3,2].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].alarm" valueReference="97" description="attack alarm on link 2-&gt;3: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].t_alarm" valueReference="98" description="time the alarm of link 2-&gt;3 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].isolated" valueReference="99" description="edge {3,2} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].omega" valueReference="100" description="frequency of DG4 as DG3 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].mP_P" valueReference="101" description="m_P*P of DG4 as DG3 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].omega_hat" valueReference="102" description="DG3's Pi estimate of omega_4, (1/beta)(zbar/beta - wbar) with zbar = beta z_4, wbar = z_4 - beta omega_4; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].r_omega" valueReference="103" description="frequency residual rx[3,4].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].mP_P_hat" valueReference="104" description="DG3's Pi estimate of m_P,4 P_4, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_4, xbar = zeta_4 + beta m_P,4 P_4; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].r_mP_P" valueReference="105" description="power residual rx[3,4].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].alarm" valueReference="106" description="attack alarm on link 4-&gt;3: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].t_alarm" valueReference="107" description="time the alarm of link 4-&gt;3 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].isolated" valueReference="108" description="edge {3,4} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].omega" valueReference="109" description="frequency of DG1 as DG4 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].mP_P" valueReference="110" description="m_P*P of DG1 as DG4 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].omega_hat" valueReference="111" description="DG4's Pi estimate of omega_1, (1/beta)(zbar/beta - wbar) with zbar = beta z_1, wbar = z_1 - beta omega_1; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].r_omega" valueReference="112" description="frequency residual rx[4,1].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].mP_P_hat" valueReference="113" description="DG4's Pi estimate of m_P,1 P_1, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_1, xbar = zeta_1 + beta m_P,1 P_1; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].r_mP_P" valueReference="114" description="power residual rx[4,1].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].alarm" valueReference="115" description="attack alarm on link 1-&gt;4: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].t_alarm" valueReference="116" description="time the alarm of link 1-&gt;4 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].isolated" valueReference="117" description="edge {4,1} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].omega" valueReference="118" description="frequency of DG3 as DG4 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].mP_P" valueReference="119" description="m_P*P of DG3 as DG4 received it over Sigma, possibly corrupted (rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].omega_hat" valueReference="120" description="DG4's Pi estimate of omega_3, (1/beta)(zbar/beta - wbar) with zbar = beta z_3, wbar = z_3 - beta omega_3; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].r_omega" valueReference="121" description="frequency residual rx[4,3].omega - omega_hat (the corruption, plus any coupling lag); 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].mP_P_hat" valueReference="122" description="DG4's Pi estimate of m_P,3 P_3, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_3, xbar = zeta_3 + beta m_P,3 P_3; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].r_mP_P" valueReference="123" description="power residual rx[4,3].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].alarm" valueReference="124" description="attack alarm on link 3-&gt;4: a residual statistic above its threshold for detection.dwell" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].t_alarm" valueReference="125" description="time the alarm of link 3-&gt;4 first rose, -1 before (s)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].isolated" valueReference="126" description="edge {4,3} removed from Sigma and Pi (either direction alarmed)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[1].z)" valueReference="127" description="dz_1/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="39"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[2].z)" valueReference="128" description="dz_2/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="44"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[3].z)" valueReference="129" description="dz_3/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="49"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[4].z)" valueReference="130" description="dz_4/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="54"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[1].zeta)" valueReference="131" description="dzeta_1/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="40"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[2].zeta)" valueReference="132" description="dzeta_2/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="45"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[3].zeta)" valueReference="133" description="dzeta_3/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="50"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[4].zeta)" valueReference="134" description="dzeta_4/dt of Pi (rad/s2); 0 with aux_layer off" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="55"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[1].omega_n)" valueReference="135" description="domega_n_1/dt = u_omega_1 + u_P_1 (rad/s2)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="36"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[2].omega_n)" valueReference="136" description="domega_n_2/dt = u_omega_2 + u_P_2 (rad/s2)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="41"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[3].omega_n)" valueReference="137" description="domega_n_3/dt = u_omega_3 + u_P_3 (rad/s2)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="46"/>
    </ScalarVariable>
    <ScalarVariable name="der(dg[4].omega_n)" valueReference="138" description="domega_n_4/dt = u_omega_4 + u_P_4 (rad/s2)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="51"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
    </Outputs>
    <Derivatives>
      <Unknown index="128" dependencies="28 30 34 39 44 54"/>
      <Unknown index="129" dependencies="28 30 32 39 44 49"/>
      <Unknown index="130" dependencies="30 32 34 44 49 54"/>
      <Unknown index="131" dependencies="28 32 34 39 49 54"/>
      <Unknown index="132" dependencies="29 31 35 40 45 55"/>
      <Unknown index="133" dependencies="29 31 33 40 45 50"/>
      <Unknown index="134" dependencies="31 33 35 45 50 55"/>
      <Unknown index="135" dependencies="29 33 35 40 50 55"/>
      <Unknown index="136" dependencies="28 29 39 40 44 45 54 55 56 57 65 66"/>
      <Unknown index="137" dependencies="30 31 39 40 44 45 49 50 74 75 83 84"/>
      <Unknown index="138" dependencies="32 33 44 45 49 50 54 55 92 93 101 102"/>
      <Unknown index="139" dependencies="34 35 39 40 49 50 54 55 110 111 119 120"/>
    </Derivatives>
    <InitialUnknowns>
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
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
