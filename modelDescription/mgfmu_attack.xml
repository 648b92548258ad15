<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mgfmu_attack_reference" guid="{99bbfa47-f390-27a5-451c-aca5b296db68}" description="Attackable communication layer Sigma of the 4-DG microgrid `reference`: passes what each DG transmits (tx[j].omega, tx[j].mP_P) to each receiver over the 8 directed links (rx[i,j].*), with bias, ramp, sinusoid, noise, replay, denial-of-service, delay and the paper's LTI attacks d' = F d + G x" version="0.1.0" generationTool="mgfmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="mgfmu_attack" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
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
    <ScalarVariable name="tx[1].omega" valueReference="0" description="frequency omega_1 of DG1 as DG1 transmits it over Sigma (rad/s; start omega*)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[2].omega" valueReference="1" description="frequency omega_2 of DG2 as DG2 transmits it over Sigma (rad/s; start omega*)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[3].omega" valueReference="2" description="frequency omega_3 of DG3 as DG3 transmits it over Sigma (rad/s; start omega*)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[4].omega" valueReference="3" description="frequency omega_4 of DG4 as DG4 transmits it over Sigma (rad/s; start omega*)" causality="input" variability="continuous">
      <Real unit="rad/s" start="314.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[1].mP_P" valueReference="4" description="droop-scaled active power m_P,1*P_1 of DG1 as DG1 transmits it over Sigma (rad/s; P in the plant's power convention)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[2].mP_P" valueReference="5" description="droop-scaled active power m_P,2*P_2 of DG2 as DG2 transmits it over Sigma (rad/s; P in the plant's power convention)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[3].mP_P" valueReference="6" description="droop-scaled active power m_P,3*P_3 of DG3 as DG3 transmits it over Sigma (rad/s; P in the plant's power convention)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tx[4].mP_P" valueReference="7" description="droop-scaled active power m_P,4*P_4 of DG4 as DG4 transmits it over Sigma (rad/s; P in the plant's power convention)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].omega" valueReference="8" description="frequency omega_2 of DG2 as DG1 receives it over the Sigma link 2-&gt;1 (rad/s); equals tx[2].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,2].mP_P" valueReference="9" description="droop-scaled active power m_P,2*P_2 of DG2 as DG1 receives it over the Sigma link 2-&gt;1 (rad/s); equals tx[2].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].omega" valueReference="10" description="frequency omega_4 of DG4 as DG1 receives it over the Sigma link 4-&gt;1 (rad/s); equals tx[4].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[1,4].mP_P" valueReference="11" description="droop-scaled active power m_P,4*P_4 of DG4 as DG1 receives it over the Sigma link 4-&gt;1 (rad/s); equals tx[4].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].omega" valueReference="12" description="frequency omega_1 of DG1 as DG2 receives it over the Sigma link 1-&gt;2 (rad/s); equals tx[1].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,1].mP_P" valueReference="13" description="droop-scaled active power m_P,1*P_1 of DG1 as DG2 receives it over the Sigma link 1-&gt;2 (rad/s); equals tx[1].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].omega" valueReference="14" description="frequency omega_3 of DG3 as DG2 receives it over the Sigma link 3-&gt;2 (rad/s); equals tx[3].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[2,3].mP_P" valueReference="15" description="droop-scaled active power m_P,3*P_3 of DG3 as DG2 receives it over the Sigma link 3-&gt;2 (rad/s); equals tx[3].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].omega" valueReference="16" description="frequency omega_2 of DG2 as DG3 receives it over the Sigma link 2-&gt;3 (rad/s); equals tx[2].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,2].mP_P" valueReference="17" description="droop-scaled active power m_P,2*P_2 of DG2 as DG3 receives it over the Sigma link 2-&gt;3 (rad/s); equals tx[2].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].omega" valueReference="18" description="frequency omega_4 of DG4 as DG3 receives it over the Sigma link 4-&gt;3 (rad/s); equals tx[4].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[3,4].mP_P" valueReference="19" description="droop-scaled active power m_P,4*P_4 of DG4 as DG3 receives it over the Sigma link 4-&gt;3 (rad/s); equals tx[4].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].omega" valueReference="20" description="frequency omega_1 of DG1 as DG4 receives it over the Sigma link 1-&gt;4 (rad/s); equals tx[1].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,1].mP_P" valueReference="21" description="droop-scaled active power m_P,1*P_1 of DG1 as DG4 receives it over the Sigma link 1-&gt;4 (rad/s); equals tx[1].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].omega" valueReference="22" description="frequency omega_3 of DG3 as DG4 receives it over the Sigma link 3-&gt;4 (rad/s); equals tx[3].omega when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rx[4,3].mP_P" valueReference="23" description="droop-scaled active power m_P,3*P_3 of DG3 as DG4 receives it over the Sigma link 3-&gt;4 (rad/s); equals tx[3].mP_P when no attack is in force" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.delta" valueReference="24" description="corruption rx[1,2].omega - tx[2].omega of link 2-&gt;1 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.delta" valueReference="25" description="corruption rx[1,2].mP_P - tx[2].mP_P of link 2-&gt;1 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.delta" valueReference="26" description="corruption rx[1,4].omega - tx[4].omega of link 4-&gt;1 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.delta" valueReference="27" description="corruption rx[1,4].mP_P - tx[4].mP_P of link 4-&gt;1 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.delta" valueReference="28" description="corruption rx[2,1].omega - tx[1].omega of link 1-&gt;2 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.delta" valueReference="29" description="corruption rx[2,1].mP_P - tx[1].mP_P of link 1-&gt;2 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.delta" valueReference="30" description="corruption rx[2,3].omega - tx[3].omega of link 3-&gt;2 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.delta" valueReference="31" description="corruption rx[2,3].mP_P - tx[3].mP_P of link 3-&gt;2 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.delta" valueReference="32" description="corruption rx[3,2].omega - tx[2].omega of link 2-&gt;3 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.delta" valueReference="33" description="corruption rx[3,2].mP_P - tx[2].mP_P of link 2-&gt;3 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.delta" valueReference="34" description="corruption rx[3,4].omega - tx[4].omega of link 4-&gt;3 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.delta" valueReference="35" description="corruption rx[3,4].mP_P - tx[4].mP_P of link 4-&gt;3 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.delta" valueReference="36" description="corruption rx[4,1].omega - tx[1].omega of link 1-&gt;4 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.delta" valueReference="37" description="corruption rx[4,1].mP_P - tx[1].mP_P of link 1-&gt;4 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.delta" valueReference="38" description="corruption rx[4,3].omega - tx[3].omega of link 3-&gt;4 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.delta" valueReference="39" description="corruption rx[4,3].mP_P - tx[3].mP_P of link 3-&gt;4 by all attacks together (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d[1]" valueReference="40" description="LTI attack state d_omega[1], added to rx[2,1].omega while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d[2]" valueReference="41" description="LTI attack state d_omega[2], added to rx[3,2].omega while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d[3]" valueReference="42" description="LTI attack state d_omega[3], added to rx[4,3].omega while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d[4]" valueReference="43" description="LTI attack state d_omega[4], added to rx[1,4].omega while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d[1]" valueReference="44" description="LTI attack state d_P[1], added to rx[2,1].mP_P while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d[2]" valueReference="45" description="LTI attack state d_P[2], added to rx[3,2].mP_P while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d[3]" valueReference="46" description="LTI attack state d_P[3], added to rx[4,3].mP_P while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d[4]" valueReference="47" description="LTI attack state d_P[4], added to rx[1,4].mP_P while in force, 0 otherwise (rad/s)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.kind" valueReference="48" description="attack on all Sigma links leaving DG1 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.t_start" valueReference="49" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.t_stop" valueReference="50" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.magnitude" valueReference="51" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.rate" valueReference="52" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.frequency" valueReference="53" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.phase" valueReference="54" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.period" valueReference="55" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.delay" valueReference="56" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.t_rec" valueReference="57" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.window" valueReference="58" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].omega.seed" valueReference="59" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.kind" valueReference="60" description="attack on all Sigma links leaving DG2 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.t_start" valueReference="61" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.t_stop" valueReference="62" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.magnitude" valueReference="63" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.rate" valueReference="64" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.frequency" valueReference="65" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.phase" valueReference="66" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.period" valueReference="67" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.delay" valueReference="68" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.t_rec" valueReference="69" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.window" valueReference="70" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].omega.seed" valueReference="71" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.kind" valueReference="72" description="attack on all Sigma links leaving DG3 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.t_start" valueReference="73" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.t_stop" valueReference="74" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.magnitude" valueReference="75" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.rate" valueReference="76" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.frequency" valueReference="77" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.phase" valueReference="78" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.period" valueReference="79" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.delay" valueReference="80" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.t_rec" valueReference="81" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.window" valueReference="82" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].omega.seed" valueReference="83" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="3" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.kind" valueReference="84" description="attack on all Sigma links leaving DG4 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.t_start" valueReference="85" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.t_stop" valueReference="86" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.magnitude" valueReference="87" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.rate" valueReference="88" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.frequency" valueReference="89" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.phase" valueReference="90" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.period" valueReference="91" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.delay" valueReference="92" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.t_rec" valueReference="93" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.window" valueReference="94" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].omega.seed" valueReference="95" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.kind" valueReference="96" description="attack on the Sigma link 2-&gt;1 (after sender[2].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.t_start" valueReference="97" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.t_stop" valueReference="98" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.magnitude" valueReference="99" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.rate" valueReference="100" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.frequency" valueReference="101" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.phase" valueReference="102" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.period" valueReference="103" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.delay" valueReference="104" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.t_rec" valueReference="105" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.window" valueReference="106" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].omega.seed" valueReference="107" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.kind" valueReference="108" description="attack on the Sigma link 4-&gt;1 (after sender[4].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.t_start" valueReference="109" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.t_stop" valueReference="110" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.magnitude" valueReference="111" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.rate" valueReference="112" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.frequency" valueReference="113" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.phase" valueReference="114" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.period" valueReference="115" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.delay" valueReference="116" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.t_rec" valueReference="117" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.window" valueReference="118" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].omega.seed" valueReference="119" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="6" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.kind" valueReference="120" description="attack on the Sigma link 1-&gt;2 (after sender[1].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.t_start" valueReference="121" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.t_stop" valueReference="122" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.magnitude" valueReference="123" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.rate" valueReference="124" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.frequency" valueReference="125" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.phase" valueReference="126" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.period" valueReference="127" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.delay" valueReference="128" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.t_rec" valueReference="129" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.window" valueReference="130" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].omega.seed" valueReference="131" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="7" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.kind" valueReference="132" description="attack on the Sigma link 3-&gt;2 (after sender[3].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.t_start" valueReference="133" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.t_stop" valueReference="134" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.magnitude" valueReference="135" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.rate" valueReference="136" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.frequency" valueReference="137" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.phase" valueReference="138" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.period" valueReference="139" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.delay" valueReference="140" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.t_rec" valueReference="141" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.window" valueReference="142" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].omega.seed" valueReference="143" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="8" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.kind" valueReference="144" description="attack on the Sigma link 2-&gt;3 (after sender[2].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.t_start" valueReference="145" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.t_stop" valueReference="146" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.magnitude" valueReference="147" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.rate" valueReference="148" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.frequency" valueReference="149" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.phase" valueReference="150" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.period" valueReference="151" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.delay" valueReference="152" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.t_rec" valueReference="153" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.window" valueReference="154" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].omega.seed" valueReference="155" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="9" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.kind" valueReference="156" description="attack on the Sigma link 4-&gt;3 (after sender[4].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.t_start" valueReference="157" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.t_stop" valueReference="158" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.magnitude" valueReference="159" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.rate" valueReference="160" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.frequency" valueReference="161" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.phase" valueReference="162" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.period" valueReference="163" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.delay" valueReference="164" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.t_rec" valueReference="165" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.window" valueReference="166" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].omega.seed" valueReference="167" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.kind" valueReference="168" description="attack on the Sigma link 1-&gt;4 (after sender[1].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.t_start" valueReference="169" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.t_stop" valueReference="170" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.magnitude" valueReference="171" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.rate" valueReference="172" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.frequency" valueReference="173" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.phase" valueReference="174" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.period" valueReference="175" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.delay" valueReference="176" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.t_rec" valueReference="177" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.window" valueReference="178" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].omega.seed" valueReference="179" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="11" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.kind" valueReference="180" description="attack on the Sigma link 3-&gt;4 (after sender[3].omega): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.t_start" valueReference="181" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.t_stop" valueReference="182" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.magnitude" valueReference="183" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.rate" valueReference="184" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.frequency" valueReference="185" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.phase" valueReference="186" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.period" valueReference="187" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.delay" valueReference="188" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.t_rec" valueReference="189" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.window" valueReference="190" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].omega.seed" valueReference="191" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="12" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.t_start" valueReference="192" description="time the LTI attack d_omega' = F d_omega + G x (x = tx[j].omega) starts from d_omega(t_start) = d0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.t_stop" valueReference="193" description="time the LTI attack on omega stops, d_omega is 0 from then on; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d0[1]" valueReference="194" description="d_omega[1](t_start), the initial corruption of rx[2,1].omega (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d0[2]" valueReference="195" description="d_omega[2](t_start), the initial corruption of rx[3,2].omega (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d0[3]" valueReference="196" description="d_omega[3](t_start), the initial corruption of rx[4,3].omega (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.d0[4]" valueReference="197" description="d_omega[4](t_start), the initial corruption of rx[1,4].omega (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.on[1]" valueReference="198" description="component 1 of d_omega (link 1-&gt;2, rx[2,1].omega) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.on[2]" valueReference="199" description="component 2 of d_omega (link 2-&gt;3, rx[3,2].omega) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.on[3]" valueReference="200" description="component 3 of d_omega (link 3-&gt;4, rx[4,3].omega) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.on[4]" valueReference="201" description="component 4 of d_omega (link 4-&gt;1, rx[1,4].omega) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[1,1]" valueReference="202" description="entry (1,1) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-5.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[1,2]" valueReference="203" description="entry (1,2) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[1,3]" valueReference="204" description="entry (1,3) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[1,4]" valueReference="205" description="entry (1,4) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[2,1]" valueReference="206" description="entry (2,1) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[2,2]" valueReference="207" description="entry (2,2) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-3.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[2,3]" valueReference="208" description="entry (2,3) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[2,4]" valueReference="209" description="entry (2,4) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[3,1]" valueReference="210" description="entry (3,1) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[3,2]" valueReference="211" description="entry (3,2) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[3,3]" valueReference="212" description="entry (3,3) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-5.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[3,4]" valueReference="213" description="entry (3,4) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[4,1]" valueReference="214" description="entry (4,1) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[4,2]" valueReference="215" description="entry (4,2) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[4,3]" valueReference="216" description="entry (4,3) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.F[4,4]" valueReference="217" description="entry (4,4) of the LTI attack matrix F of d_omega' = F d_omega + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-3.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[1,1]" valueReference="218" description="entry (1,1) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.001"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[1,2]" valueReference="219" description="entry (1,2) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.002"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[1,3]" valueReference="220" description="entry (1,3) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.003"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[1,4]" valueReference="221" description="entry (1,4) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.004"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[2,1]" valueReference="222" description="entry (2,1) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.003"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[2,2]" valueReference="223" description="entry (2,2) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.001"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[2,3]" valueReference="224" description="entry (2,3) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.004"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[2,4]" valueReference="225" description="entry (2,4) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.002"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[3,1]" valueReference="226" description="entry (3,1) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[3,2]" valueReference="227" description="entry (3,2) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[3,3]" valueReference="228" description="entry (3,3) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[3,4]" valueReference="229" description="entry (3,4) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[4,1]" valueReference="230" description="entry (4,1) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[4,2]" valueReference="231" description="entry (4,2) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[4,3]" valueReference="232" description="entry (4,3) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="lti.omega.G[4,4]" valueReference="233" description="entry (4,4) of the LTI attack matrix G of d_omega' = F d_omega + G x, x = tx[j].omega (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.kind" valueReference="234" description="attack on all Sigma links leaving DG1 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.t_start" valueReference="235" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.t_stop" valueReference="236" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.magnitude" valueReference="237" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.rate" valueReference="238" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.frequency" valueReference="239" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.phase" valueReference="240" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.period" valueReference="241" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.delay" valueReference="242" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.t_rec" valueReference="243" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.window" valueReference="244" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[1].mP_P.seed" valueReference="245" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="13" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.kind" valueReference="246" description="attack on all Sigma links leaving DG2 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.t_start" valueReference="247" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.t_stop" valueReference="248" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.magnitude" valueReference="249" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.rate" valueReference="250" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.frequency" valueReference="251" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.phase" valueReference="252" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.period" valueReference="253" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.delay" valueReference="254" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.t_rec" valueReference="255" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.window" valueReference="256" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[2].mP_P.seed" valueReference="257" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="14" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.kind" valueReference="258" description="attack on all Sigma links leaving DG3 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.t_start" valueReference="259" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.t_stop" valueReference="260" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.magnitude" valueReference="261" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.rate" valueReference="262" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.frequency" valueReference="263" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.phase" valueReference="264" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.period" valueReference="265" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.delay" valueReference="266" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.t_rec" valueReference="267" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.window" valueReference="268" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[3].mP_P.seed" valueReference="269" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="15" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.kind" valueReference="270" description="attack on all Sigma links leaving DG4 (before the link attacks): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.t_start" valueReference="271" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.t_stop" valueReference="272" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.magnitude" valueReference="273" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.rate" valueReference="274" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.frequency" valueReference="275" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.phase" valueReference="276" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.period" valueReference="277" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.delay" valueReference="278" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.t_rec" valueReference="279" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.window" valueReference="280" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sender[4].mP_P.seed" valueReference="281" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="16" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.kind" valueReference="282" description="attack on the Sigma link 2-&gt;1 (after sender[2].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.t_start" valueReference="283" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.t_stop" valueReference="284" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.magnitude" valueReference="285" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.rate" valueReference="286" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.frequency" valueReference="287" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.phase" valueReference="288" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.period" valueReference="289" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.delay" valueReference="290" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.t_rec" valueReference="291" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.window" valueReference="292" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,2].mP_P.seed" valueReference="293" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="17" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.kind" valueReference="294" description="attack on the Sigma link 4-&gt;1 (after sender[4].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.t_start" valueReference="295" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.t_stop" valueReference="296" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.magnitude" valueReference="297" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.rate" valueReference="298" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.frequency" valueReference="299" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.phase" valueReference="300" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.period" valueReference="301" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.delay" valueReference="302" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.t_rec" valueReference="303" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.window" valueReference="304" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[1,4].mP_P.seed" valueReference="305" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="18" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.kind" valueReference="306" description="attack on the Sigma link 1-&gt;2 (after sender[1].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.t_start" valueReference="307" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.t_stop" valueReference="308" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.magnitude" valueReference="309" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.rate" valueReference="310" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.frequency" valueReference="311" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.phase" valueReference="312" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.period" valueReference="313" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.delay" valueReference="314" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.t_rec" valueReference="315" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.window" valueReference="316" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,1].mP_P.seed" valueReference="317" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="19" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.kind" valueReference="318" description="attack on the Sigma link 3-&gt;2 (after sender[3].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.t_start" valueReference="319" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.t_stop" valueReference="320" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.magnitude" valueReference="321" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.rate" valueReference="322" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.frequency" valueReference="323" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.phase" valueReference="324" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.period" valueReference="325" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.delay" valueReference="326" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.t_rec" valueReference="327" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.window" valueReference="328" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[2,3].mP_P.seed" valueReference="329" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="20" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.kind" valueReference="330" description="attack on the Sigma link 2-&gt;3 (after sender[2].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.t_start" valueReference="331" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.t_stop" valueReference="332" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.magnitude" valueReference="333" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.rate" valueReference="334" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.frequency" valueReference="335" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.phase" valueReference="336" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.period" valueReference="337" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.delay" valueReference="338" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.t_rec" valueReference="339" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.window" valueReference="340" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,2].mP_P.seed" valueReference="341" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="21" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.kind" valueReference="342" description="attack on the Sigma link 4-&gt;3 (after sender[4].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.t_start" valueReference="343" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.t_stop" valueReference="344" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.magnitude" valueReference="345" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.rate" valueReference="346" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.frequency" valueReference="347" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.phase" valueReference="348" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.period" valueReference="349" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.delay" valueReference="350" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.t_rec" valueReference="351" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.window" valueReference="352" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[3,4].mP_P.seed" valueReference="353" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="22" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.kind" valueReference="354" description="attack on the Sigma link 1-&gt;4 (after sender[1].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.t_start" valueReference="355" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.t_stop" valueReference="356" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.magnitude" valueReference="357" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.rate" valueReference="358" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.frequency" valueReference="359" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.phase" valueReference="360" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.period" valueReference="361" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.delay" valueReference="362" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.t_rec" valueReference="363" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.window" valueReference="364" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,1].mP_P.seed" valueReference="365" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="23" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.kind" valueReference="366" description="attack on the Sigma link 3-&gt;4 (after sender[3].mP_P): 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 noise, 5 replay, 6 denial of service, 7 delay; see docs/attack-ports.md" causality="parameter" variability="tunable">
      <Integer start="0" min="0" max="7"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.t_start" valueReference="367" description="time the attack starts (in force for t_start &lt;= t &lt; t_stop) (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.t_stop" valueReference="368" description="time the attack stops; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.magnitude" valueReference="369" description="bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.rate" valueReference="370" description="ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)" causality="parameter" variability="tunable">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.frequency" valueReference="371" description="sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)" causality="parameter" variability="tunable">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.phase" valueReference="372" description="sinusoid phase at t_start (kind 3) (rad)" causality="parameter" variability="tunable">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.period" valueReference="373" description="noise sample period: a new independent value every period from t_start (kind 4), &gt; 0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.delay" valueReference="374" description="transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay &gt; 0 (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.t_rec" valueReference="375" description="start of the replay recording window (kind 5) (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.window" valueReference="376" description="length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start &gt;= t_rec+T (kind 5); 0 records nothing (s)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link[4,3].mP_P.seed" valueReference="377" description="seed of the noise (kind 4); the sequence depends on it only" causality="parameter" variability="fixed">
      <Integer start="24" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.t_start" valueReference="378" description="time the LTI attack d_P' = F d_P + G x (x = tx[j].mP_P) starts from d_P(t_start) = d0 (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="30.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.t_stop" valueReference="379" description="time the LTI attack on mP_P stops, d_P is 0 from then on; default 1e300 = never (s)" causality="parameter" variability="tunable">
      <Real unit="s" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d0[1]" valueReference="380" description="d_P[1](t_start), the initial corruption of rx[2,1].mP_P (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d0[2]" valueReference="381" description="d_P[2](t_start), the initial corruption of rx[3,2].mP_P (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d0[3]" valueReference="382" description="d_P[3](t_start), the initial corruption of rx[4,3].mP_P (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.d0[4]" valueReference="383" description="d_P[4](t_start), the initial corruption of rx[1,4].mP_P (rad/s)" causality="parameter" variability="tunable">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.on[1]" valueReference="384" description="component 1 of d_P (link 1-&gt;2, rx[2,1].mP_P) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.on[2]" valueReference="385" description="component 2 of d_P (link 2-&gt;3, rx[3,2].mP_P) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.on[3]" valueReference="386" description="component 3 of d_P (link 3-&gt;4, rx[4,3].mP_P) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.on[4]" valueReference="387" description="component 4 of d_P (link 4-&gt;1, rx[1,4].mP_P) takes part in the attack; off components stay 0" causality="parameter" variability="tunable">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[1,1]" valueReference="388" description="entry (1,1) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-2.5"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[1,2]" valueReference="389" description="entry (1,2) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[1,3]" valueReference="390" description="entry (1,3) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[1,4]" valueReference="391" description="entry (1,4) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[2,1]" valueReference="392" description="entry (2,1) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[2,2]" valueReference="393" description="entry (2,2) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-3.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[2,3]" valueReference="394" description="entry (2,3) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[2,4]" valueReference="395" description="entry (2,4) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[3,1]" valueReference="396" description="entry (3,1) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[3,2]" valueReference="397" description="entry (3,2) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[3,3]" valueReference="398" description="entry (3,3) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-2.5"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[3,4]" valueReference="399" description="entry (3,4) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[4,1]" valueReference="400" description="entry (4,1) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[4,2]" valueReference="401" description="entry (4,2) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[4,3]" valueReference="402" description="entry (4,3) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.F[4,4]" valueReference="403" description="entry (4,4) of the LTI attack matrix F of d_P' = F d_P + G x (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-3.0"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[1,1]" valueReference="404" description="entry (1,1) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.035"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[1,2]" valueReference="405" description="entry (1,2) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.036"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[1,3]" valueReference="406" description="entry (1,3) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.037"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[1,4]" valueReference="407" description="entry (1,4) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.038"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[2,1]" valueReference="408" description="entry (2,1) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.088"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[2,2]" valueReference="409" description="entry (2,2) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.085"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[2,3]" valueReference="410" description="entry (2,3) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.086"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[2,4]" valueReference="411" description="entry (2,4) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="-0.087"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[3,1]" valueReference="412" description="entry (3,1) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.037"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[3,2]" valueReference="413" description="entry (3,2) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.038"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[3,3]" valueReference="414" description="entry (3,3) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.035"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[3,4]" valueReference="415" description="entry (3,4) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.036"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[4,1]" valueReference="416" description="entry (4,1) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.086"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[4,2]" valueReference="417" description="entry (4,2) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.087"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[4,3]" valueReference="418" description="entry (4,3) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.088"/>
    </ScalarVariable>
    <ScalarVariable name="lti.mP_P.G[4,4]" valueReference="419" description="entry (4,4) of the LTI attack matrix G of d_P' = F d_P + G x, x = tx[j].mP_P (1/s)" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.085"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
