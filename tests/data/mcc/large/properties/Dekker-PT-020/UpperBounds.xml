<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>Dekker-PT-020-UpperBounds-00</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>flag_1_9</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-01</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-02</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_14</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-03</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p0_2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-04</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_13</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-05</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_9</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-06</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p3_7</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-07</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_1</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-08</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p3_13</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-09</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p3_11</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-10</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_14</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-11</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>flag_0_8</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-12</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p0_8</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-13</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_7</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-14</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>flag_1_14</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>Dekker-PT-020-UpperBounds-15</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1_11</place>
      </place-bound>
    </formula>
  </property>
</property-set>
